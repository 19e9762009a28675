"""Borrowed array views for the compiled loops: no reference counting in the inner loops.

numba counts the references of every array a compiled function holds: each slice, each
tuple unpacked and each call into a function that is not inlined adds and drops a reference
with an atomic instruction on the array's memory-information block.  On the engine's
right-hand side that was about half of an evaluation (some 80 atomic pairs), and in a batch
the members' threads update the same blocks of the shared model arrays.  A *borrowed* view
is the same array (data, shape, strides) without a memory-information block, so numba's
reference counting skips it, and every slice taken from it is borrowed too.

The rule for using them: a borrowed view never outlives its owner.  A loop borrows its
arguments (owned by the caller for the whole call) and the scratch it allocates itself, and
calls :func:`keep_alive` on that scratch before every return, so that numba does not free it
as soon as the owner's name is last used.
"""

from __future__ import annotations

from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def borrowed(typingctx, arr):
    """A view of the array ``arr`` without reference counting (see the module docstring)."""
    if not isinstance(arr, types.Array):
        return None

    def codegen(context, builder, signature, args):
        return _borrow_value(context, builder, arr, args[0])

    return arr(arr), codegen


def _borrow_value(context, builder, typ, value):
    """The borrowed copy of a value of type typ: arrays without their memory-information
    block, tuples element by element, anything else as it is."""
    if isinstance(typ, types.Array):
        src = context.make_array(typ)(context, builder, value=value)
        dst = context.make_array(typ)(context, builder)
        for name in ("data", "shape", "strides", "itemsize", "nitems"):
            setattr(dst, name, getattr(src, name))
        dst.meminfo = cgutils.get_null_value(dst.meminfo.type)
        dst.parent = cgutils.get_null_value(dst.parent.type)
        return dst._getvalue()
    if isinstance(typ, types.BaseTuple):
        items = [_borrow_value(context, builder, t, builder.extract_value(value, k)) for k, t in enumerate(typ.types)]
        return context.make_tuple(builder, typ, items)
    return value


@intrinsic
def borrowed_all(typingctx, tup):
    """A tuple (of arrays, nested tuples of arrays) with every array borrowed: a call that
    passes it on counts no references (the owner keeps the arrays alive)."""
    if not isinstance(tup, types.BaseTuple):
        return None

    def codegen(context, builder, signature, args):
        return _borrow_value(context, builder, signature.args[0], args[0])

    return tup(tup), codegen


@intrinsic
def keep_alive(typingctx, arr):
    """A use of ``arr`` that emits no code: the owner of borrowed views stays alive up to it."""

    def codegen(context, builder, signature, args):
        return context.get_dummy_value()

    return types.none(arr), codegen


@njit(cache=True, error_model="numpy", inline="always")
def borrow_model(M):
    """The model tuple of :mod:`flightdyn.engine.core` as borrowed views."""
    return (
        borrowed(M[0]),
        borrowed(M[1]),
        borrowed(M[2]),
        borrowed(M[3]),
        borrowed(M[4]),
        borrowed(M[5]),
        borrowed(M[6]),
        borrowed(M[7]),
        borrowed(M[8]),
        borrowed(M[9]),
        borrowed(M[10]),
        borrowed(M[11]),
        borrowed(M[12]),
        borrowed(M[13]),
        borrowed(M[14]),
        borrowed(M[15]),
        borrowed(M[16]),
    )
