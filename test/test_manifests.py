"""
Every dependency key of every package.xml is one rosdep can resolve on a real Jazzy install.

A key is accepted if it is a ROS 2 Jazzy package, a package of this workspace (``src/*``), a
system key that exists upstream (``tools/rosdep_keys.txt``, with where and when it was read), or
a rule this workspace defines itself (``tools/rosdep.yaml``). A misspelt or invented key
(``python3-filterpy`` where rosdistro has ``python3-filterpy-pip``) fails here instead of in
``rosdep install`` on the user's machine.
"""

from pathlib import Path
import xml.etree.ElementTree as ET

import pytest

ROOT = Path(__file__).resolve().parents[1]
MANIFESTS = sorted(ROOT.glob('src/*/package.xml'))
DEPEND_TAGS = ('depend', 'build_depend', 'build_export_depend', 'buildtool_depend',
               'buildtool_export_depend', 'exec_depend', 'test_depend', 'doc_depend')

# ROS 2 Jazzy packages (released in ros2/rosdistro jazzy/distribution.yaml) that the
# packages here may name; rosdep resolves them to ros-jazzy-* packages.
JAZZY_PACKAGES = {
    'rclpy', 'launch', 'launch_ros', 'launch_testing', 'launch_testing_ros',
    'std_msgs', 'std_srvs', 'geometry_msgs', 'sensor_msgs', 'diagnostic_msgs', 'rosgraph_msgs',
    'rcl_interfaces', 'builtin_interfaces', 'lifecycle_msgs', 'ament_index_python',
    'ament_flake8', 'ament_pep257', 'ament_copyright', 'ament_xmllint', 'ament_mypy',
    'ament_lint_auto', 'ament_lint_common', 'rosbag2_py', 'ros2bag', 'ros2launch',
    'rosidl_runtime_py',
}


def _listed_keys():
    lines = (ROOT / 'tools' / 'rosdep_keys.txt').read_text().splitlines()
    return {ln.strip() for ln in lines if ln.strip() and not ln.lstrip().startswith('#')}


def _workspace_rules():
    # Top-level keys of the workspace's own rosdep source (no YAML parser needed).
    text = (ROOT / 'tools' / 'rosdep.yaml').read_text()
    return {ln.split(':', 1)[0] for ln in text.splitlines()
            if ln and not ln[0].isspace() and not ln.startswith('#') and ':' in ln}


def _workspace_packages():
    return {ET.parse(p).getroot().findtext('name') for p in MANIFESTS}


def _keys(manifest):
    root = ET.parse(manifest).getroot()
    return [(tag, e.text.strip()) for tag in DEPEND_TAGS for e in root.findall(tag)]


def test_the_workspace_has_manifests():
    assert len(MANIFESTS) >= 4, MANIFESTS


def test_key_list_names_its_source():
    head = (ROOT / 'tools' / 'rosdep_keys.txt').read_text()
    assert 'ros/rosdistro' in head and 'commit' in head and 'read 20' in head


@pytest.mark.parametrize('manifest', MANIFESTS, ids=lambda p: p.parent.name)
def test_every_dependency_key_resolves(manifest):
    known = JAZZY_PACKAGES | _listed_keys() | _workspace_rules() | _workspace_packages()
    unknown = [f'<{tag}>{key}' for tag, key in _keys(manifest) if key not in known]
    assert not unknown, (f'{manifest.relative_to(ROOT)}: keys rosdep cannot resolve: {unknown}; '
                         'see tools/rosdep_keys.txt')


@pytest.mark.parametrize('manifest', MANIFESTS, ids=lambda p: p.parent.name)
def test_no_dependency_is_listed_twice(manifest):
    keys = _keys(manifest)
    assert len(keys) == len(set(keys)), keys


@pytest.mark.parametrize('manifest', MANIFESTS, ids=lambda p: p.parent.name)
def test_a_package_with_a_launch_file_depends_on_launch_and_what_it_starts(manifest):
    pkg = manifest.parent
    launch_files = sorted((pkg / 'launch').glob('*.launch.py'))
    if not launch_files:
        pytest.skip(f'{pkg.name} ships no launch file')
    deps = {key for tag, key in _keys(manifest) if tag in ('exec_depend', 'depend')}
    assert {'launch', 'launch_ros'} <= deps, deps
    started = set()
    for f in launch_files:
        text = f.read_text()
        started |= {name for name in _workspace_packages() if f"package='{name}'" in text}
    started.discard(pkg.name)
    assert started <= deps, f'{pkg.name} starts {sorted(started - deps)} without exec_depend'


@pytest.mark.parametrize('manifest', MANIFESTS, ids=lambda p: p.parent.name)
def test_linters_are_test_dependencies(manifest):
    deps = {key for tag, key in _keys(manifest) if tag == 'test_depend'}
    assert {'ament_copyright', 'ament_flake8', 'ament_pep257', 'python3-pytest'} <= deps, deps
