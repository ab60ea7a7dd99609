"""Print requirements/constraints.txt from the current venv.

Usage: .venv/bin/python tools/freeze_constraints.py > requirements/constraints.txt

Only distributions that pip installed are listed: the CMake-installed
egg-infos inside the ROS wheels (rclpy, std_msgs, ...) are not on PyPI,
and the project itself (editable install) is left out.
"""
import json
from importlib.metadata import distributions

HEADER = """\
# Exact versions of everything pip installs into .venv, transitive
# dependencies included, so every machine gets the same set (the ros-jazzy-*
# meta-packages pin their ros-* dependencies only with ~=). Used as
# `pip install -c`; add packages to the requirement files, then regenerate:
#   .venv/bin/python tools/freeze_constraints.py > requirements/constraints.txt"""


def editable(dist):
    url = json.loads(dist.read_text("direct_url.json") or "{}")
    return url.get("dir_info", {}).get("editable", False)


pins = {
    f"{d.metadata['Name'].lower().replace('_', '-')}=={d.version}"
    for d in distributions()
    if (d.read_text("INSTALLER") or "").strip() == "pip"
    and d.metadata["Name"] != "pip"
    and not editable(d)
}
print(HEADER)
print("\n".join(sorted(pins)))
