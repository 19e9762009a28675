"""The peers' environment: optvl's fixed library link repaired (flightdyn.peers)."""

import os

import pytest

from flightdyn import peers


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="the link exists on Linux only")
def test_a_dangling_optvl_link_is_pointed_at_this_environment(tmp_path, monkeypatch):
    """A link left by a deleted environment (it dangles) is replaced by one into this
    environment's optvl libraries; a right link is left alone."""
    import importlib.util

    spec = importlib.util.find_spec("optvl")
    if spec is None:
        pytest.skip("optvl (AVL) is not installed: the link is not needed")
    link = tmp_path / "optvl.libs"
    os.symlink(tmp_path / "deleted-env" / "optvl.libs", link)
    monkeypatch.setattr(peers, "OPTVL_LIBS_LINK", str(link))
    assert not link.exists()
    assert peers.ensure_optvl_libs()
    want = os.path.realpath(os.path.join(list(spec.submodule_search_locations)[0], "..", "optvl.libs"))
    assert os.path.realpath(link) == want and link.exists()
    assert peers.ensure_optvl_libs() and os.path.realpath(link) == want
