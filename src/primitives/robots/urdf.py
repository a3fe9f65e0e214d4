"""An arm of one's own from a URDF: :func:`from_urdf`.

The file is checked here (its links and joints, its mesh paths) and read by both backends in
``_urdf`` (which :func:`~primitives.robots.load` uses for its URDF arms too).
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._validation import as_vector, positive
from ..errors import FileFormatError, InvalidParameterError, MissingFileError, UnknownNameError
from ._urdf import UrdfArm, description

if TYPE_CHECKING:  # pragma: no cover
    import numpy.typing as npt

    from .library import RobotArm

__all__ = ["from_urdf"]

#: Mesh formats MuJoCo reads.
MESH_FORMATS = (".stl", ".obj", ".msh")
_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")


def from_urdf(path: str | os.PathLike[str], ee: str, *,
              ee_offset: npt.ArrayLike = (0.0, 0.0, 0.0), locked: Iterable[str] = (),
              home: npt.ArrayLike | None = None, torque_limits: npt.ArrayLike | None = None,
              package_dirs: Mapping[str, str | os.PathLike[str]]
              | Sequence[str | os.PathLike[str]] | None = None,
              collisions: bool = True, timestep: float = 0.001,
              name: str | None = None) -> RobotArm:
    """An arm of one's own from its URDF, with both backends read from the same file.

    Parameters
    ----------
    path : str or path-like
        The URDF file (xacro expanded).
    ee : str
        The link the end effector ``"ee"`` is fixed in (a Pinocchio frame and a MuJoCo body).
    ee_offset : array_like, shape (3,)
        Where ``"ee"`` sits in that link's frame [m].
    locked : iterable of str
        Joints to remove, locked at zero (fingers, say): the arm's joints are the others.
    home : array_like, shape (n,), optional
        Where simulations start by default [rad or m]; zero, clipped into the joint ranges,
        by default.
    torque_limits : array_like, shape (n,), optional
        Motor limits [N m or N], positive (``inf``: unlimited); by default the URDF's
        ``<limit effort>``, which every joint then needs.
    package_dirs : mapping or sequence of path-like, optional
        Where ``package://name/...`` mesh paths lead: ``{name: folder}``, or folders that hold
        a folder ``name``. By default the URDF's own folders and their parents are searched
        (a URDF inside its package, as ROS lays them out).
    collisions : bool
        Keep the collision geometry (MuJoCo reads STL, OBJ and MSH meshes). ``False`` drops it
        (the arm then touches nothing), for a URDF whose collision meshes are in another format.
    timestep : float
        MuJoCo's physics step [s].
    name : str, optional
        The arm's name; the URDF's ``<robot name>`` by default.

    Returns
    -------
    RobotArm
        With its Pinocchio model built, and MuJoCo's reading of the file checked against it
        (mass matrix, gravity torque, ``"ee"``: see
        :func:`~primitives.robots.library.disagreement`).

    Raises
    ------
    MissingFileError
        No such file, a ``package://`` path no folder resolves, or a missing mesh file.
    FileFormatError
        Not a URDF, a collision mesh MuJoCo cannot read, or what a parser refused (its reason
        included).
    UnknownNameError
        ``ee`` is not a link, or a ``locked`` name is not a joint.
    InvalidParameterError
        A joint type the library does not control (floating, planar), a mimic joint left
        unlocked, a joint without an effort limit and no ``torque_limits``, bad shapes or
        values; or the two readings of the file differ.
    """
    from .library import _Description, disagreement

    if not isinstance(path, str | os.PathLike):
        raise InvalidParameterError(f"path must be a file path; got {type(path).__name__}")
    file = Path(path)
    if not file.is_file():
        what = "is a folder, not a file" if file.is_dir() else "does not exist"
        raise MissingFileError(f"path {str(file)!r} {what}")
    text = file.read_text()
    root = _parse(text, file)
    text = _resolve_meshes(text, root, file, package_dirs, collisions)
    spec = UrdfArm(_name(ee, "ee"), tuple(as_vector(ee_offset, "ee_offset", 3).tolist()),
                   tuple(_name(j, "locked") for j in locked),
                   None if home is None else tuple(as_vector(home, "home").tolist()),
                   None if torque_limits is None
                   else tuple(np.asarray(torque_limits, dtype=float).ravel().tolist()),
                   positive(timestep, "timestep"), own=True)
    _check_structure(root, spec)
    label = name if name is not None else root.get("name") or file.stem
    label = _name(label, "name")
    desc = _Description(label, *description(label, text, spec))
    desc.base()  # Pinocchio's reading, now: its errors belong to this call
    arm = desc.arm()
    why = disagreement(arm)
    if why is not None:
        raise InvalidParameterError(f"{file}: MuJoCo and Pinocchio read this URDF differently: "
                                    f"{why}")
    return arm


def _name(x: object, what: str) -> str:
    if not isinstance(x, str) or not x:
        raise InvalidParameterError(f"{what} must be a non-empty name; got {x!r}")
    return x


def _parse(text: str, file: Path) -> ET.Element:
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise FileFormatError(f"{file} is not XML: {exc}") from exc
    if root.tag != "robot":
        raise FileFormatError(f"{file} is not a URDF (its root is <{root.tag}>, not <robot>)")
    return root


def _check_structure(root: ET.Element, spec: UrdfArm) -> None:
    """The URDF's links and joints as the arm needs them, refused by name otherwise."""
    links = [link.get("name", "") for link in root.findall("link")]
    if spec.ee_parent not in links:
        raise UnknownNameError("link", spec.ee_parent, links)
    joints = {j.get("name", ""): j for j in root.findall("joint")}  # not those of transmissions
    movable = [n for n, j in joints.items() if j.get("type") != "fixed"]
    for n in spec.locked:
        if n not in movable:
            raise UnknownNameError("joint", n, movable)
    for n, j in joints.items():
        kind = j.get("type")
        if kind not in _JOINT_TYPES and n not in spec.locked:
            raise InvalidParameterError(
                f"joint {n!r} is {kind!r}: the library controls revolute, continuous and "
                f"prismatic joints (a moving base is not an arm; lock it or fix it)")
        mimic = j.find("mimic")
        if mimic is not None and kind != "fixed" and n not in spec.locked:
            raise InvalidParameterError(
                f"joint {n!r} mimics {mimic.get('joint')!r}: the library controls independent "
                f"joints; lock it (locked=[{n!r}, ...])")


def _resolve_meshes(text: str, root: ET.Element, file: Path,
                    package_dirs: Mapping[str, str | os.PathLike[str]]
                    | Sequence[str | os.PathLike[str]] | None, collisions: bool) -> str:
    """``text`` with the visual geometry dropped and every kept mesh an absolute path."""
    text = re.sub(r"<visual\b.*?</visual>|<visual\b[^>]*/>", "", text, flags=re.S)
    if not collisions:
        text = re.sub(r"<collision\b.*?</collision>|<collision\b[^>]*/>", "", text, flags=re.S)
    where: dict[str, str] = {}  # mesh filename: the link of its first collision geometry
    for link in root.findall("link"):
        for col in link.iter("collision") if collisions else ():
            for mesh in col.iter("mesh"):
                where.setdefault(mesh.get("filename", ""), link.get("name", ""))
    resolved = {f: _resolve(f, file, package_dirs, link) for f, link in where.items()}
    for f, p in resolved.items():
        if p.suffix.lower() not in MESH_FORMATS:
            raise FileFormatError(
                f"MuJoCo cannot read the collision mesh {f!r} of link {where[f]!r} "
                f"({p.suffix or 'no extension'}; it reads {', '.join(MESH_FORMATS)}): convert "
                f"it, or pass collisions=False (the arm then touches nothing)")
    return re.sub(r'filename="([^"]*)"',
                  lambda m: f'filename="{resolved.get(m.group(1), m.group(1))}"', text)


def _resolve(uri: str, file: Path, package_dirs: Mapping[str, str | os.PathLike[str]]
             | Sequence[str | os.PathLike[str]] | None, link: str) -> Path:
    """The file a URDF mesh path names (``package://``, ``file://`` or relative)."""
    if uri.startswith("file://"):
        path = Path(uri[len("file://"):])
    elif uri.startswith("package://"):
        package, _, rest = uri[len("package://"):].partition("/")
        if isinstance(package_dirs, Mapping):
            folders = [Path(package_dirs[package])] if package in package_dirs else []
        else:
            bases = [Path(d) for d in package_dirs or ()] or list(file.resolve().parents)
            folders = [b for b in bases if b.name == package] + [b / package for b in bases]
        found = [f / rest for f in folders if (f / rest).is_file()]
        if not found:
            looked = "the folders given in package_dirs" if package_dirs is not None \
                else f"the folders above {file}"
            raise MissingFileError(
                f"mesh {uri!r} of link {link!r}: no package {package!r} with that file in "
                f"{looked}; pass package_dirs={{{package!r}: folder}}")
        return found[0]
    else:
        path = Path(uri) if os.path.isabs(uri) else file.parent / uri
    if not path.is_file():
        raise MissingFileError(f"mesh {uri!r} of link {link!r}: no file {str(path)!r}")
    return path


