"""What kind of model a text is, told from its root element (a model read without a file name).

A model given on the standard input (``urdfscrew analyse - < robot.urdf``) has no extension:
:func:`model_suffix` tells its format from its first element, and the file extension the readers
then see:

- ``<robot>`` declaring the xacro namespace, or using ``<xacro:...>`` elements:
  ``.urdf.xacro``;
- ``<robot>``: ``.urdf`` (then every URDF reader applies: the urdfscrew format, URDF+,
  onshape-to-robot, Gazebo joints, example-parallel-robots with ``--loops``);
- ``<sdf>``: ``.sdf``;
- ``<mujoco>``: ``.xml`` (MJCF).

Only the text up to the root element's start tag is parsed here (entities are not expanded
beyond it); the reader of the format parses the whole.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from ..errors import ModelError

#: File extension of each root element (a ``<robot>`` using xacro: ``.urdf.xacro``).
SUFFIXES = {"robot": ".urdf", "sdf": ".sdf", "mujoco": ".xml"}
#: What is accepted, for messages.
ACCEPTED = ("<robot> (URDF, or xacro when it declares the xacro namespace), <sdf> (SDFormat) or"
            " <mujoco> (MJCF)")
_CHUNK = 1 << 16


def model_suffix(data: bytes, name: str = "<stdin>") -> str:
    """The file extension of the model ``data`` holds, from its root element (module docstring).

    Args:
        data: the model's bytes (UTF-8 XML).
        name: how messages name the text.

    Returns:
        ``".urdf"``, ``".urdf.xacro"``, ``".sdf"`` or ``".xml"``.

    Raises:
        ModelError: empty, not XML before its root element, or another root element.
    """
    if not data.strip():
        raise ModelError(f"is empty; expected a model whose root element is {ACCEPTED}", name)
    parser = ET.XMLPullParser(events=("start-ns", "start"))
    namespaces: list[str] = []
    root = None
    try:
        for i in range(0, len(data), _CHUNK):
            parser.feed(data[i:i + _CHUNK])
            for event, item in parser.read_events():
                if event == "start-ns":
                    namespaces.append(item[1])
                else:
                    root = item.tag
                    break
            if root is not None:
                break
        if root is None:
            parser.close()
    except ET.ParseError as exc:
        raise ModelError(f"is not XML (at line {exc.position[0]}); expected a model whose root"
                         f" element is {ACCEPTED}", name) from None
    if root is None:  # pragma: no cover - close() raises for XML without an element
        raise ModelError(f"holds no XML element; expected {ACCEPTED}", name)
    tag = root.rpartition("}")[2]
    if tag not in SUFFIXES:
        raise ModelError(f"the root element is <{tag}>; expected {ACCEPTED}", name)
    if tag == "robot" and (any("xacro" in ns for ns in namespaces) or b"<xacro:" in data):
        return ".urdf.xacro"
    return SUFFIXES[tag]
