"""AVL ``.avl`` geometry files (M. Drela & H. Youngren, *AVL 3.30 User Primer*, "Geometry
Input File") and the equivalent YAML form, read into a :class:`~flightdyn.aero.vlm.geometry.Geometry`.

BODY blocks are skipped with a warning (slender bodies are not modelled), CDCL and DESIGN
are read and ignored with a warning; every error names the file, the line and the text.
The keywords read are listed in ``docs/vlm.md`` ("AVL file support").

Usage::

    from flightdyn.aero.vlm import load_geometry, read_avl
    geom = read_avl("plane.avl")              # AVL 3.x format
    geom = load_geometry("plane.yaml")        # same model, YAML form
"""

from __future__ import annotations

import math
import shlex
from pathlib import Path
from typing import Any

from ...errors import GeometryError, InputError
from .geometry import DEG, CamberLine, Control, Geometry, Section, Surface, camber_from_coordinates, naca4

_SURFACE_KEYS = (
    "COMP",
    "INDE",
    "YDUP",
    "SCAL",
    "TRAN",
    "ANGL",
    "NOWA",
    "NOAL",
    "NOLO",
    "SECT",
    "NACA",
    "AIRF",
    "AFIL",
    "CONT",
    "CLAF",
    "CDCL",
    "DESI",
)
_TOP_KEYS = ("SURF", "BODY")


class _Lines:
    """Significant lines of a file as (line number, text), comments removed."""

    def __init__(self, text: str, name: str):
        self.name = name
        self.items: list[tuple[int, str]] = []
        for i, raw in enumerate(text.splitlines(), start=1):
            s = raw.strip()
            if not s or s[0] in "#!":
                continue
            s = s.split("!")[0].rstrip()
            if s:
                self.items.append((i, s))
        self.pos = 0

    def more(self) -> bool:
        return self.pos < len(self.items)

    def peek(self) -> tuple[int, str]:
        return self.items[self.pos]

    def next(self, what: str) -> tuple[int, str]:
        if not self.more():
            last = self.items[-1][0] if self.items else 0
            raise GeometryError(f"{self.name}:{last}: file ends where {what} was expected")
        item = self.items[self.pos]
        self.pos += 1
        return item

    def error(self, lineno: int, text: str, expected: str) -> GeometryError:
        return GeometryError(f"{self.name}:{lineno}: '{text}': expected {expected}")

    def numbers(self, what: str, nmin: int, nmax: int | None = None) -> tuple[int, str, list[float]]:
        lineno, text = self.next(what)
        vals = _leading_numbers(text)
        if len(vals) < nmin:
            raise self.error(lineno, text, f"{what} ({nmin} number{'s' if nmin > 1 else ''})")
        for v in vals:
            if not math.isfinite(v):
                raise self.error(lineno, text, f"{what} as finite numbers")
        return lineno, text, vals[: nmax or len(vals)]


def _leading_numbers(text: str) -> list[float]:
    out = []
    for tok in text.replace(",", " ").split():
        try:
            out.append(float(tok.replace("d", "e").replace("D", "E")))
        except ValueError:
            break
    return out


def _key(text: str) -> str:
    return text.split()[0][:4].upper() if text.split() else ""


def _is_number_line(text: str) -> bool:
    return bool(_leading_numbers(text))


def read_avl(path: str | Path, text: str | None = None) -> Geometry:
    """Read an AVL geometry file.

    Parameters
    ----------
    path : str or Path
        The ``.avl`` file (its name is used in messages, and AFILE paths resolve against
        its folder).
    text : str or None, optional
        The file's text, read from ``path`` when None.

    Returns
    -------
    Geometry
        With ``source`` the path and ``warnings`` what was skipped (also issued as
        ``UserWarning``).

    Raises
    ------
    GeometryError
        A malformed file, naming the line and its text.
    InputError
        A file that cannot be read.

    Examples
    --------
    >>> g = read_avl("wing.avl", text='''Wing
    ... 0.0
    ... 0 0 0.0
    ... 10.0 1.0 10.0
    ... 0.25 0 0
    ... SURFACE
    ... wing
    ... 4 1.0 8 1.0
    ... YDUPLICATE
    ... 0.0
    ... SECTION
    ... 0 0 0 1.0 0
    ... SECTION
    ... 0 5 0 1.0 0
    ... ''')
    >>> g.title, g.sref, [s.name for s in g.surfaces]
    ('Wing', 10.0, ['wing'])
    """
    path = Path(path)
    name = path.name
    if text is None:
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError as exc:
            raise InputError(f"{path}: cannot read AVL file ({exc.strerror})") from None
    L = _Lines(text, name)
    warnings: list[str] = []
    if not L.more():
        raise GeometryError(f"{name}: empty file; expected an AVL header (title, Mach, iYsym iZsym Zsym, ...)")
    _, title = L.next("the title")
    _, _, (mach,) = L.numbers("Mach", 1, 1)
    ln, tx, sym = L.numbers("iYsym iZsym Zsym", 3, 3)
    iysym, izsym, zsym = int(sym[0]), int(sym[1]), sym[2]
    if iysym not in (-1, 0, 1) or izsym not in (-1, 0, 1):
        raise L.error(ln, tx, "iYsym and iZsym each -1, 0 or 1")
    ln, tx, (sref, cref, bref) = L.numbers("Sref Cref Bref", 3, 3)
    if min(sref, cref, bref) <= 0:
        raise L.error(ln, tx, "positive Sref Cref Bref")
    _, _, xyz = L.numbers("Xref Yref Zref", 3, 3)
    cdp = 0.0
    if L.more() and _is_number_line(L.peek()[1]):
        _, _, (cdp,) = L.numbers("CDp", 1, 1)
    if not 0.0 <= mach < 1.0:
        raise GeometryError(f"{name}: Mach {mach:g} on the header; expected 0 <= Mach < 1 (Prandtl-Glauert)")

    surfaces: list[Surface] = []
    while L.more():
        ln, tx = L.next("SURFACE or BODY")
        key = _key(tx)
        if key == "SURF":
            surfaces.append(_read_surface(L, ln, path, warnings))
        elif key == "BODY":
            _, bname = L.next("the body name")
            warnings.append(f"{name}:{ln}: BODY '{bname.strip()}' skipped (slender bodies are not modelled)")
            L.numbers("Nbody Bspace", 1)
            while L.more() and _key(L.peek()[1]) not in _TOP_KEYS:
                bl, bt = L.next("body data")
                if _key(bt) in ("YDUP", "SCAL", "TRAN", "BFIL"):
                    L.next("the body keyword's data")
                elif not _is_number_line(bt):
                    raise L.error(bl, bt, "a BODY keyword (YDUPLICATE, SCALE, TRANSLATE, BFILE)")
        else:
            raise L.error(ln, tx, "SURFACE or BODY")
    if not surfaces:
        raise GeometryError(f"{name}: no SURFACE found; expected at least one lifting surface")
    for srf in surfaces:
        if srf.y_duplicate is not None and iysym != 0:
            raise GeometryError(
                f"{srf.where}: surface '{srf.name}' uses YDUPLICATE with iYsym = {iysym}; "
                "expected iYsym = 0 (the primer forbids both: the image would coincide)"
            )
    if warnings:
        import warnings as _w

        for msg in warnings:
            _w.warn(msg, UserWarning, stacklevel=2)
    return Geometry(
        surfaces=tuple(surfaces),
        sref=sref,
        cref=cref,
        bref=bref,
        xyz_ref=tuple(xyz),
        mach=mach,
        iysym=iysym,
        izsym=izsym,
        zsym=zsym,
        cdp=cdp,
        title=title.strip(),
        source=str(path),
        warnings=tuple(warnings),
    )


def _read_surface(L: _Lines, ln0: int, path: Path, warnings: list[str]) -> Surface:
    name = path.name
    _, sname = L.next("the surface name")
    sname = sname.strip()
    ln, tx, v = L.numbers("Nchord Cspace [Nspan Sspace]", 2)
    if v[0] < 1 or v[0] != int(v[0]):
        raise L.error(ln, tx, "Nchord a positive integer")
    nchord, cspace = int(v[0]), v[1]
    nspan = sspace = None
    if len(v) >= 4:
        if v[2] < 1 or v[2] != int(v[2]):
            raise L.error(ln, tx, "Nspan a positive integer")
        nspan, sspace = int(v[2]), v[3]
    elif len(v) == 3:
        raise L.error(ln, tx, "Nchord Cspace, or Nchord Cspace Nspan Sspace (4 numbers)")
    for val in (cspace, sspace if sspace is not None else 0.0):
        if abs(val) > 3.0:
            raise L.error(ln, tx, "spacing parameters between -3 and 3")
    comp = ydup = None
    scale = (1.0, 1.0, 1.0)
    trans = (0.0, 0.0, 0.0)
    dainc = 0.0
    flags = {"nowake": False, "noalbe": False, "noload": False}
    sections: list[dict[str, Any]] = []
    while L.more() and _key(L.peek()[1]) not in _TOP_KEYS:
        ln, tx = L.next("a surface keyword")
        key = _key(tx)
        where = f"{name}:{ln}"
        if key in ("COMP", "INDE"):
            _, _, (c,) = L.numbers("Lcomp", 1, 1)
            comp = int(c)
        elif key == "YDUP":
            _, _, (ydup,) = L.numbers("Ydupl", 1, 1)
        elif key == "SCAL":
            _, _, s = L.numbers("Xscale Yscale Zscale", 3, 3)
            scale = tuple(s)
        elif key == "TRAN":
            _, _, t = L.numbers("dX dY dZ", 3, 3)
            trans = tuple(t)
        elif key == "ANGL":
            _, _, (dainc,) = L.numbers("dAinc", 1, 1)
        elif key == "NOWA":
            flags["nowake"] = True
        elif key == "NOAL":
            flags["noalbe"] = True
        elif key == "NOLO":
            flags["noload"] = True
        elif key == "SECT":
            sl, st, s = L.numbers("Xle Yle Zle Chord Ainc [Nspan Sspace]", 5)
            sec: dict[str, Any] = {
                "le": s[:3],
                "chord": s[3],
                "ainc": s[4],
                "where": f"{name}:{sl}",
                "text": st,
                "controls": [],
                "camber": CamberLine.flat(),
                "claf": 1.0,
            }
            if len(s) >= 7:
                if s[5] < 1 or s[5] != int(s[5]):
                    raise L.error(sl, st, "Nspan a positive integer")
                if abs(s[6]) > 3:
                    raise L.error(sl, st, "Sspace between -3 and 3")
                sec["nspan"], sec["sspace"] = int(s[5]), s[6]
            elif len(s) == 6:
                raise L.error(sl, st, "Xle Yle Zle Chord Ainc, optionally followed by Nspan Sspace")
            sections.append(sec)
        elif key == "CDCL" and not sections:
            # AVL allows a surface-wide CDCL before the first SECTION; polars are ignored here too
            L.numbers("CL1 CD1 CL2 CD2 CL3 CD3", 6)
            if not any("CDCL" in w for w in warnings):
                warnings.append(f"{where}: CDCL section polars are ignored (give CD0 or a polar to the aero model)")
        elif key in ("NACA", "AIRF", "AFIL", "CONT", "CLAF", "CDCL", "DESI"):
            if not sections:
                raise L.error(ln, tx, f"{tx.split()[0]} only after a SECTION")
            sec = sections[-1]
            xr = _leading_numbers(" ".join(tx.split()[1:]))
            x_range = (xr[0], xr[1]) if len(xr) >= 2 else (0.0, 1.0)
            if key == "NACA":
                cl, ct = L.next("a NACA 4-digit code")
                code = ct.split()[0]
                try:
                    sec["camber"] = naca4(code, x_range)
                except GeometryError:
                    raise L.error(
                        cl, ct, "a 4-digit NACA code such as 2412 (5-digit sections are not supported)"
                    ) from None
            elif key == "AIRF":
                xs, ys = [], []
                while L.more():
                    cl, ct = L.peek()
                    nums = _leading_numbers(ct)
                    if len(nums) < 2:
                        break
                    L.next("coordinates")
                    xs.append(nums[0])
                    ys.append(nums[1])
                sec["camber"] = camber_from_coordinates(xs, ys, name="inline airfoil", x_range=x_range, source=where)
            elif key == "AFIL":
                cl, ct = L.next("an airfoil file name")
                try:
                    fname = shlex.split(ct)[0]
                except ValueError:
                    fname = ct.strip().strip('"')
                fpath = Path(fname)
                if not fpath.is_absolute():
                    fpath = path.parent / fpath
                sec["camber"] = _read_airfoil_file(fpath, f"{name}:{cl}", ct, x_range)
            elif key == "CONT":
                cl, ct = L.next("CONTROL data: name gain Xhinge XYZhvec SgnDup")
                parts = ct.split()
                nums = _leading_numbers(" ".join(parts[1:]))
                if len(parts) < 7 or len(nums) < 6:
                    raise L.error(cl, ct, "name gain Xhinge Xhvec Yhvec Zhvec SgnDup (a name and 6 numbers)")
                if abs(nums[1]) > 1.0:
                    raise L.error(cl, ct, "Xhinge between -1 and 1 (a chord fraction)")
                sec["controls"].append(
                    Control(
                        name=parts[0], gain=nums[0], x_hinge=nums[1], hinge_vector=tuple(nums[2:5]), sgn_dup=nums[5]
                    )
                )
            elif key == "CLAF":
                _, _, (claf,) = L.numbers("CLaf", 1, 1)
                sec["claf"] = claf
            elif key == "CDCL":
                L.numbers("CL1 CD1 CL2 CD2 CL3 CD3", 6)
                if not any("CDCL" in w for w in warnings):
                    warnings.append(f"{where}: CDCL section polars are ignored (give CD0 or a polar to the aero model)")
            elif key == "DESI":
                L.next("DName Wdes")
                warnings.append(f"{where}: DESIGN variables are ignored")
        else:
            raise L.error(
                ln,
                tx,
                "a surface keyword ("
                + ", ".join(
                    [
                        "COMPONENT",
                        "YDUPLICATE",
                        "SCALE",
                        "TRANSLATE",
                        "ANGLE",
                        "NOWAKE",
                        "NOALBE",
                        "NOLOAD",
                        "SECTION",
                        "NACA",
                        "AIRFOIL",
                        "AFILE",
                        "CONTROL",
                        "CLAF",
                        "CDCL",
                        "DESIGN",
                    ]
                )
                + ") or SURFACE/BODY",
            )
    if len(sections) < 2:
        raise GeometryError(
            f"{name}:{ln0}: surface '{sname}' has {len(sections)} SECTION(s); expected at least two (root and tip)"
        )
    secs = []
    for s in sections:
        le = tuple(s["le"][k] * scale[k] + trans[k] for k in range(3))
        chord = s["chord"] * scale[0]
        if not chord > 0:
            raise GeometryError(f"{s['where']}: '{s['text']}': chord {chord:g}; expected a chord > 0")
        if nspan is None and "nspan" not in s and s is not sections[-1]:
            raise GeometryError(
                f"{s['where']}: '{s['text']}': no Nspan Sspace on this SECTION nor on the "
                f"SURFACE line of '{sname}'; expected one of them"
            )
        secs.append(
            Section(
                leading_edge=le,
                chord=chord,
                incidence=(s["ainc"] + dainc) * DEG,
                camber=s["camber"],
                n_span=s.get("nspan"),
                s_space=s.get("sspace", 1.0),
                controls=tuple(s["controls"]),
                claf=s["claf"],
                where=s["where"],
            )
        )
    return Surface(
        name=sname,
        sections=tuple(secs),
        n_chord=nchord,
        c_space=cspace,
        n_span=nspan,
        s_space=sspace if sspace is not None else 1.0,
        y_duplicate=None if ydup is None else ydup,
        component=comp,
        where=f"{name}:{ln0}",
        **flags,
    )


def _read_airfoil_file(fpath: Path, where: str, text: str, x_range) -> CamberLine:
    try:
        lines = fpath.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        raise GeometryError(
            f"{where}: '{text}': airfoil file {fpath} cannot be read; expected an existing XFOIL-type coordinate file"
        ) from None
    xs, ys = [], []
    for k, line in enumerate(lines):
        nums = _leading_numbers(line)
        if len(nums) >= 2:
            xs.append(nums[0])
            ys.append(nums[1])
        elif k > 0 and xs:
            break
    return camber_from_coordinates(xs, ys, name=fpath.stem, x_range=x_range, source=f"{fpath.name} ({where})")


# ----------------------------------------------------------------------------- YAML form
def geometry_from_mapping(data: dict, source: str = "geometry", base_dir: Path | None = None) -> Geometry:
    """Build a geometry from its YAML form (lengths accept units, angles in degrees).

    Parameters
    ----------
    data : dict
        The mapping, laid out as below.
    source : str, optional
        Its name, for messages.
    base_dir : Path or None, optional
        The folder ``afile`` paths resolve against (the working folder when None).

    Returns
    -------
    Geometry

    Raises
    ------
    GeometryError
        A missing or malformed entry, naming its field.

    Notes
    -----
    The layout::

        title: rectangular wing
        mach: 0.0
        reference: {area: 10 m^2, chord: 1 m, span: 10 m, point: [0.25, 0, 0]}
        symmetry: {iysym: 0, izsym: 0, zsym: 0}     # optional
        cdp: 0.0                                    # optional
        surfaces:
          - name: wing
            n_chord: 8
            c_space: 1.0
            n_span: 12          # optional here, else per section
            s_space: -2.0
            y_duplicate: 0.0    # optional
            sections:
              - {le: [0, 0, 0], chord: 1.0, incidence: 2 deg, naca: "2412"}
              - {le: [0, 5, 0], chord: 1.0, controls: [{name: aileron, gain: 1, x_hinge: 0.75, sgn_dup: -1}]}
    """
    from ...units import to_si

    base_dir = base_dir or Path(".")

    def err(field, value, expected):
        return GeometryError(file=source, field=field, value=value, expected=expected)

    def length(v, f):
        return to_si(v, "length", field=f, file=source, default_unit="m")

    def angle_deg(v, f):
        return to_si(v, "angle", field=f, file=source, default_unit="deg")

    if not isinstance(data, dict):
        raise err("(top)", type(data).__name__, "a mapping with 'reference' and 'surfaces'")
    ref = data.get("reference")
    if not isinstance(ref, dict):
        raise err("reference", ref, "a mapping {area, chord, span, point}")
    sref = to_si(ref.get("area"), "area", field="reference.area", file=source, default_unit="m^2")
    cref = length(ref.get("chord"), "reference.chord")
    bref = length(ref.get("span"), "reference.span")
    pt = ref.get("point", [0, 0, 0])
    if not isinstance(pt, (list, tuple)) or len(pt) != 3:
        raise err("reference.point", pt, "three lengths [x, y, z]")
    xyz = tuple(length(v, "reference.point") for v in pt)
    sym = data.get("symmetry", {}) or {}
    surfaces = []
    raw_surfs = data.get("surfaces")
    if not isinstance(raw_surfs, list) or not raw_surfs:
        raise err("surfaces", raw_surfs, "a list of surfaces")
    for i, s in enumerate(raw_surfs):
        f = f"surfaces[{i}]"
        if not isinstance(s, dict):
            raise err(f, s, "a mapping")
        secs = []
        for j, sec in enumerate(s.get("sections") or []):
            fj = f"{f}.sections[{j}]"
            le = sec.get("le")
            if not isinstance(le, (list, tuple)) or len(le) != 3:
                raise err(f"{fj}.le", le, "three lengths [x, y, z]")
            camber = CamberLine.flat()
            if "naca" in sec:
                camber = naca4(str(sec["naca"]).zfill(4))
            elif "afile" in sec:
                p = Path(sec["afile"])
                camber = _read_airfoil_file(p if p.is_absolute() else base_dir / p, f"{source} {fj}", str(p), (0, 1))
            controls = []
            for k, c in enumerate(sec.get("controls") or []):
                try:
                    controls.append(
                        Control(
                            name=str(c["name"]),
                            gain=float(c.get("gain", 1.0)),
                            x_hinge=float(c.get("x_hinge", 0.75)),
                            hinge_vector=tuple(float(v) for v in c.get("hinge_vector", (0, 0, 0))),
                            sgn_dup=float(c.get("sgn_dup", 1.0)),
                        )
                    )
                except (KeyError, TypeError, ValueError):
                    raise err(f"{fj}.controls[{k}]", c, "{name, gain, x_hinge, hinge_vector, sgn_dup}") from None
            secs.append(
                Section(
                    leading_edge=tuple(length(v, f"{fj}.le") for v in le),
                    chord=length(sec.get("chord"), f"{fj}.chord"),
                    incidence=angle_deg(sec.get("incidence", 0.0), f"{fj}.incidence"),
                    camber=camber,
                    n_span=sec.get("n_span"),
                    s_space=float(sec.get("s_space", 1.0)),
                    controls=tuple(controls),
                    claf=float(sec.get("claf", 1.0)),
                    where=f"{source} {fj}",
                )
            )
        ydup = s.get("y_duplicate")
        surfaces.append(
            Surface(
                name=str(s.get("name", f"surface{i}")),
                sections=tuple(secs),
                n_chord=int(s.get("n_chord", 8)),
                c_space=float(s.get("c_space", 1.0)),
                n_span=s.get("n_span"),
                s_space=float(s.get("s_space", 1.0)),
                y_duplicate=None if ydup is None else length(ydup, f"{f}.y_duplicate"),
                component=s.get("component"),
                where=f"{source} {f}",
            )
        )
    return Geometry(
        surfaces=tuple(surfaces),
        sref=sref,
        cref=cref,
        bref=bref,
        xyz_ref=xyz,
        mach=float(data.get("mach", 0.0)),
        iysym=int(sym.get("iysym", 0)),
        izsym=int(sym.get("izsym", 0)),
        zsym=length(sym.get("zsym", 0.0), "symmetry.zsym"),
        cdp=float(data.get("cdp", 0.0)),
        title=str(data.get("title", "")),
        source=source,
    )


def load_geometry(name_or_path: str | Path) -> Geometry:
    """Read a geometry: an ``.avl`` file, a YAML geometry, or a bundled example by name.

    Parameters
    ----------
    name_or_path : str or Path
        A path, or the name of a bundled example (``"vlm-uav.avl"``).  A YAML file holds the
        geometry's mapping, or an aircraft-style file with it under ``geometry``.

    Returns
    -------
    Geometry

    Raises
    ------
    InputError
        No such file, or YAML that does not parse.
    GeometryError
        A malformed geometry.

    Examples
    --------
    >>> g = load_geometry("vlm-uav.avl")
    >>> g.control_names
    ('aileron', 'elevator', 'rudder')
    """
    from ...examples import resolve

    p = resolve(name_or_path, kind="geometry file")
    if p.suffix.lower() in (".yaml", ".yml"):
        import yaml

        from ...io.strict_yaml import load_yaml

        try:
            data = load_yaml(p.read_text(encoding="utf-8"), p.name)  # duplicate keys refused
        except yaml.YAMLError as exc:
            raise InputError(f"{p.name}: not valid YAML ({exc})") from None
        if isinstance(data, dict) and "geometry" in data and "surfaces" not in data:
            data = data["geometry"]
        return geometry_from_mapping(data, source=p.name, base_dir=p.parent)
    return read_avl(p)
