"""An arm of one's own from a URDF: :func:`from_urdf`.

The file is checked here (its links and joints, its mesh paths) and read by both backends in
``_urdf`` (which :func:`~primitives.robots.load` uses for its URDF arms too).
"""

from __future__ import annotations

import copy
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._validation import as_vector, positive
from ..errors import FileFormatError, InvalidParameterError, MissingFileError, UnknownNameError
from ._urdf import OWN_COMPILER, UrdfArm, description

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
              | Sequence[str | os.PathLike[str]] | str | os.PathLike[str] | None = None,
              collisions: bool = True, timestep: float | None = None,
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
    package_dirs : path-like, mapping or sequence of path-like, optional
        Where ``package://name/...`` mesh paths lead: ``{name: folder}``, or a folder (or
        folders) that holds a folder ``name``. By default the URDF's own folders and their
        parents are searched (a URDF inside its package, as ROS lays them out).
    collisions : bool
        Keep the collision geometry (MuJoCo reads STL, OBJ and MSH meshes). ``False`` drops it
        (the arm then touches nothing), for a URDF whose collision meshes are in another format.
    timestep : float, optional
        MuJoCo's physics step [s]: the file's own ``<mujoco><option timestep>`` if it has one,
        else 0.001. The integrator is the file's ``<option integrator>`` if it names one, else
        Euler.
    name : str, optional
        The arm's name; the URDF's ``<robot name>`` by default.

    Returns
    -------
    RobotArm
        With its Pinocchio model built, and MuJoCo's reading of the file checked against it
        (``primitives.robots.library.disagreement``). The joints' position limits are
        those MuJoCo simulates (it ignores a range of zero width), in both models.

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
        unlocked, a joint without an effort limit and no ``torque_limits``, joints whose order
        the two parsers do not agree on (a branching tree), a ``home`` outside the joint
        ranges, bad shapes or values; or the two readings of the file differ (mass matrix,
        gravity torque, the position of every frame both have).
    """
    from .library import _Description, disagreement

    if not isinstance(path, str | os.PathLike):
        raise InvalidParameterError(f"path must be a file path; got {type(path).__name__}")
    if not isinstance(collisions, bool):
        raise InvalidParameterError(f"collisions must be True or False; got {collisions!r}")
    if isinstance(locked, str | bytes):
        raise InvalidParameterError(f"locked must be a list of joint names; got the string "
                                    f"{locked!r} (write locked=[{locked!r}])")
    if not isinstance(locked, Iterable):
        raise InvalidParameterError(f"locked must be a list of joint names; got {locked!r}")
    file = Path(path)
    if not file.is_file():
        what = "is a folder, not a file" if file.is_dir() else "does not exist"
        raise MissingFileError(f"path {str(file)!r} {what}")
    root = _parse(file)
    option = root.find("mujoco/option")
    own = {} if option is None else option.attrib
    if timestep is None and "timestep" not in own:
        timestep = 0.001
    spec = UrdfArm(_name(ee, "ee"), tuple(as_vector(ee_offset, "ee_offset", 3).tolist()),
                   tuple(_name(j, "locked") for j in locked),
                   None if home is None else tuple(as_vector(home, "home").tolist()),
                   None if torque_limits is None else _torque_limits(torque_limits),
                   None if timestep is None else positive(timestep, "timestep"),
                   euler="integrator" not in own, own=True)
    _check_structure(root, spec)
    _resolve_meshes(root, file, _folders(package_dirs), collisions)
    label = _name(name if name is not None else root.get("name") or file.stem, "name")
    desc = _Description(label, *description(label, _mujoco_text(root), _pinocchio_text(root),
                                            spec))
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


def _torque_limits(x: npt.ArrayLike) -> tuple[float, ...]:
    """Positive numbers, inf allowed (their count is checked once the joints are known)."""
    try:
        lim = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        lim = np.array([np.nan])
    if lim.ndim != 1 or np.isnan(lim).any() or (lim <= 0).any():
        raise InvalidParameterError(
            f"torque_limits must be positive numbers (inf for none), one per joint; got {x!r}")
    return tuple(lim.tolist())


def _folders(package_dirs: Mapping[str, str | os.PathLike[str]]
             | Sequence[str | os.PathLike[str]] | str | os.PathLike[str] | None
             ) -> Mapping[str, Path] | list[Path] | None:
    """``package_dirs`` as a mapping of packages to folders or a list of folders."""
    if package_dirs is None:
        return None
    what = ("package_dirs must be a folder, folders, or a mapping of package names to "
            "folders; got ")
    if isinstance(package_dirs, str | os.PathLike):
        return [Path(package_dirs)]  # one folder
    if isinstance(package_dirs, Mapping):
        if not all(isinstance(k, str) and isinstance(v, str | os.PathLike)
                   for k, v in package_dirs.items()):
            raise InvalidParameterError(f"{what}{package_dirs!r}")
        return {k: Path(v) for k, v in package_dirs.items()}
    if not isinstance(package_dirs, Iterable):
        raise InvalidParameterError(f"{what}{package_dirs!r}")
    folders = list(package_dirs)
    if not all(isinstance(d, str | os.PathLike) for d in folders):
        raise InvalidParameterError(f"{what}{package_dirs!r}")
    return [Path(d) for d in folders]


def _parse(file: Path) -> ET.Element:
    try:
        root = ET.fromstring(file.read_bytes())  # bytes: the XML declaration's encoding holds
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
    if "ee" in links:
        raise InvalidParameterError("the URDF has a link named 'ee', the name of the end "
                                    "effector's frame in both models: rename the link")
    joints = {j.get("name", ""): j for j in root.findall("joint")}  # not those of transmissions
    movable = [n for n, j in joints.items() if j.get("type") != "fixed"]
    for n in spec.locked:
        if n not in movable:
            raise UnknownNameError("joint", n, movable)
    for n, j in joints.items():
        kind = j.get("type")
        if kind not in _JOINT_TYPES:
            raise InvalidParameterError(
                f"joint {n!r} is {kind!r}: the library controls revolute, continuous and "
                f"prismatic joints (a moving base is not an arm: make it fixed in the file)")
        if kind == "fixed":
            continue
        mimic = j.find("mimic")
        if mimic is not None and n not in spec.locked:
            raise InvalidParameterError(
                f"joint {n!r} mimics {mimic.get('joint')!r}: the library controls independent "
                f"joints; lock it (locked=[{n!r}, ...])")
        limit = j.find("limit")
        if limit is None and kind != "continuous":
            raise FileFormatError(f"joint {n!r} is {kind} without a <limit> (which a URDF needs "
                                  f"for revolute and prismatic joints)")
        effort = None if limit is None else limit.get("effort")
        try:
            bad = effort is not None and not float(effort) >= 0.0
        except ValueError:
            bad = True
        if bad:
            raise FileFormatError(f"joint {n!r} has effort={effort!r}: a limit is a number >= 0")


def _resolve_meshes(root: ET.Element, file: Path,
                    folders: Mapping[str, Path] | list[Path] | None, collisions: bool) -> None:
    """Drop the visual geometry, and the collision geometry unless ``collisions``.

    Every kept mesh path becomes an absolute path of a file MuJoCo can read.
    """
    for link in root.findall("link"):
        for tag in ("visual",) if collisions else ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
        for mesh in link.iter("mesh"):
            uri = mesh.get("filename", "")
            path = _resolve(uri, file, folders, link.get("name", ""))
            if path.suffix.lower() not in MESH_FORMATS:
                raise FileFormatError(
                    f"MuJoCo cannot read the collision mesh {uri!r} of link "
                    f"{link.get('name')!r} ({path.suffix or 'no extension'}; it reads "
                    f"{', '.join(MESH_FORMATS)}): convert it, or pass collisions=False (the arm "
                    f"then touches nothing)")
            mesh.set("filename", str(path))


def _resolve(uri: str, file: Path, folders: Mapping[str, Path] | list[Path] | None,
             link: str) -> Path:
    """The file a URDF mesh path names (``package://``, ``file://`` or relative)."""
    if uri.startswith("file://"):
        path = Path(uri[len("file://"):])
    elif uri.startswith("package://"):
        package, _, rest = uri[len("package://"):].partition("/")
        if isinstance(folders, Mapping):
            where = [folders[package]] if package in folders else []
        else:
            bases = folders if folders is not None else list(file.resolve().parents)
            where = [b for b in bases if b.name == package] + [b / package for b in bases]
        found = [f / rest for f in where if (f / rest).is_file()]
        if not found:
            looked = "the folders given in package_dirs" if folders is not None \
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


def _mujoco_text(root: ET.Element) -> str:
    """The URDF for MuJoCo: its compiler settings merged into the file's own ``<mujoco>``."""
    tree = copy.deepcopy(root)
    block = tree.find("mujoco")
    if block is None:
        block = ET.Element("mujoco")
        tree.insert(0, block)
    compiler = block.find("compiler")
    if compiler is None:
        compiler = ET.SubElement(block, "compiler")
    for k, v in OWN_COMPILER.items():
        compiler.set(k, v)
    return ET.tostring(tree, encoding="unicode")


def _pinocchio_text(root: ET.Element) -> str:
    """The URDF for Pinocchio: continuous joints as revolute ones.

    One angle each, not a cos/sin pair, with the limit element such a joint needs (the ranges
    come from MuJoCo).
    """
    tree = copy.deepcopy(root)
    for j in tree.findall("joint"):
        if j.get("type") == "continuous":
            j.set("type", "revolute")
            limit = j.find("limit")
            if limit is None:
                limit = ET.SubElement(j, "limit")
            for k, v in (("lower", "-1e10"), ("upper", "1e10"), ("effort", "0"),
                         ("velocity", "0")):
                if limit.get(k) is None or k in ("lower", "upper"):
                    limit.set(k, v)
    for j in tree.findall("joint"):  # an effort is optional in the URDF, needed by its parser
        limit = j.find("limit")
        if limit is not None:
            for k in ("effort", "velocity"):
                if limit.get(k) is None:
                    limit.set(k, "0")
    return ET.tostring(tree, encoding="unicode")
