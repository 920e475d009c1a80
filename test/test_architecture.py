"""
The shape of the workspace, read statically from the sources (``ast``, nothing imported).

* the modules of every package import each other without a cycle;
* the monitor (the runtime modules of bearing_features and bearing_health) never imports
  the simulator, and the contract (bearing_msgs_py) imports no other package of ours;
* no module uses a private name (``_name``) of another package;
* each package's package.xml declares every non-stdlib module its runtime modules import
  (exec_depend) and every one its tests import (exec_depend or test_depend), under the key
  rosdep knows it by.
"""

import ast
from pathlib import Path
import sys
import xml.etree.ElementTree as ET

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = sorted(p.name for p in (ROOT / 'src').iterdir() if (p / 'package.xml').exists())

# Offline study code (thesis-table reproduction, evaluation on data sets, plots, reports,
# training): it is leaving the runtime packages for a study package of its own, and may
# use the simulator until then. Everything else in these packages runs in the monitor.
OFFLINE = {
    'bearing_health': {'evaluate.py', 'dataset.py', 'report.py', 'train.py', 'baselines.py',
                       'plots/'},
    'bearing_features': {'studies.py', 'evaluation.py'},
}
MONITOR = ('bearing_features', 'bearing_health')

# import name -> the key a package.xml declares for it: a ROS package name, a package of this
# workspace, or the rosdep key (the ones tools/rosdep_keys.txt lists, or tools/rosdep.yaml
# defines, as test_manifests.py checks: filterpy and rosbags are pip rules upstream).
KEYS = {
    'rclpy': 'rclpy',
    'numpy': 'python3-numpy',
    'scipy': 'python3-scipy',
    'yaml': 'python3-yaml',
    'pywt': 'python3-pywt',
    'rosbags': 'python3-rosbags-pip',
    'filterpy': 'python3-filterpy-pip',
    'numba': 'python3-numba',
    'matplotlib': 'python3-matplotlib',
    'pytest': 'python3-pytest',
    'hypothesis': 'python3-hypothesis',
    'ament_index_python': 'ament_index_python',
    'launch': 'launch',
    'launch_ros': 'launch_ros',
    'std_msgs': 'std_msgs',
    'std_srvs': 'std_srvs',
    'geometry_msgs': 'geometry_msgs',
    'diagnostic_msgs': 'diagnostic_msgs',
    'sensor_msgs': 'sensor_msgs',
    'rcl_interfaces': 'rcl_interfaces',
    'builtin_interfaces': 'builtin_interfaces',
    'rosgraph_msgs': 'rosgraph_msgs',
    # the ament linters' own modules, imported by the template lint tests
    'ament_copyright': 'ament_copyright',
    'ament_flake8': 'ament_flake8',
    'ament_pep257': 'ament_pep257',
    **{p: p for p in PACKAGES},
}


class Module:
    """One source module of a package: its dotted name and what it imports."""

    def __init__(self, package, path):
        self.package = package
        self.path = path
        base = ROOT / 'src' / package
        parts = list(path.relative_to(base).with_suffix('').parts)
        self.is_init = parts[-1] == '__init__'
        if self.is_init:
            parts = parts[:-1]
        self.name = '.'.join(parts)
        self.rel = path.relative_to(base / package).as_posix()
        self.tree = ast.parse(path.read_text(encoding='utf-8'), filename=str(path))

    @property
    def offline(self):
        return any(self.rel == o or (o.endswith('/') and self.rel.startswith(o))
                   for o in OFFLINE.get(self.package, ()))

    def _absolute(self, node):
        if not node.level:
            return node.module or ''
        pkg = self.name.split('.') if self.is_init else self.name.split('.')[:-1]
        base = pkg[:len(pkg) - node.level + 1]
        return '.'.join(base + ([node.module] if node.module else []))

    def imports(self):
        """Yield ``(dotted target, imported names or None, node)`` of every import."""
        for node in ast.walk(self.tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    yield a.name, None, node
            elif isinstance(node, ast.ImportFrom):
                yield self._absolute(node), [a.name for a in node.names], node


def _modules():
    mods = []
    for pkg in PACKAGES:
        for path in sorted((ROOT / 'src' / pkg / pkg).rglob('*.py')):
            mods.append(Module(pkg, path))
    return mods


MODULES = _modules()
BY_NAME = {m.name: m for m in MODULES}


def _targets(mod):
    """Workspace modules ``mod`` imports (the most specific module each import names)."""
    for target, names, node in mod.imports():
        for name in names or [None]:
            full = f'{target}.{name}' if name else target
            if full in BY_NAME:
                yield BY_NAME[full], node
            elif target in BY_NAME:
                yield BY_NAME[target], node


def _cycle():
    graph = {m.name: sorted({t.name for t, _ in _targets(m) if t.name != m.name})
             for m in MODULES}
    state, stack = {}, []

    def visit(n):
        state[n] = 'open'
        stack.append(n)
        for t in graph[n]:
            if state.get(t) == 'open':
                return stack[stack.index(t):] + [t]
            if t not in state:
                found = visit(t)
                if found:
                    return found
        stack.pop()
        state[n] = 'done'
        return None

    for n in graph:
        if n not in state:
            found = visit(n)
            if found:
                return found
    return None


def test_the_sources_were_found():
    assert set(PACKAGES) >= {'bearing_msgs_py', 'bearing_sim', 'bearing_features',
                             'bearing_health'}
    assert len(MODULES) > 40
    assert BY_NAME['bearing_sim.scenario'].package == 'bearing_sim'


def test_module_imports_have_no_cycle():
    cycle = _cycle()
    assert cycle is None, 'import cycle: ' + ' -> '.join(cycle)


def _top(target):
    return target.split('.')[0]


@pytest.mark.parametrize('package', MONITOR)
def test_the_monitor_never_imports_the_simulator(package):
    bad = [f'{m.rel}:{node.lineno}' for m in MODULES if m.package == package and not m.offline
           for target, _names, node in m.imports() if _top(target) == 'bearing_sim']
    assert not bad, f'{package} runtime modules import bearing_sim: {bad}'


def test_the_contract_imports_no_other_package_of_ours():
    bad = [f'{m.rel}:{node.lineno} {target}' for m in MODULES if m.package == 'bearing_msgs_py'
           for target, _names, node in m.imports()
           if _top(target) in PACKAGES and _top(target) != 'bearing_msgs_py']
    assert not bad, bad


def _private(name):
    return name.startswith('_') and not name.startswith('__')


def test_no_private_name_is_used_across_packages():
    bad = []
    for m in MODULES:
        aliases = {}   # local name -> workspace module it is bound to
        for target, names, node in m.imports():
            if _top(target) not in PACKAGES or _top(target) == m.package:
                continue
            if names is None:
                for a in node.names:
                    if a.asname and a.name in BY_NAME:
                        aliases[a.asname] = a.name
                continue
            for a in node.names:
                full = f'{target}.{a.name}'
                if _private(a.name):
                    bad.append(f'{m.rel}:{node.lineno} imports {full}')
                elif full in BY_NAME:
                    aliases[a.asname or a.name] = full
        for node in ast.walk(m.tree):
            if (isinstance(node, ast.Attribute) and _private(node.attr)
                    and isinstance(node.value, ast.Name) and node.value.id in aliases):
                bad.append(f'{m.rel}:{node.lineno} uses {aliases[node.value.id]}.{node.attr}')
    assert not bad, bad


def _declared(package, tags=('depend', 'exec_depend')):
    root = ET.parse(ROOT / 'src' / package / 'package.xml').getroot()
    return {e.text.strip() for tag in tags for e in root.iter(tag)}


def _third_party(trees, own, local=()):
    """``{top-level module: 'file:line'}`` of the non-stdlib imports in ``trees``."""
    needed = {}
    for where, tree in trees:
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                tops = [a.name.split('.')[0] for a in node.names]
            elif isinstance(node, ast.ImportFrom) and not node.level:
                tops = [(node.module or '').split('.')[0]]
            else:
                continue
            for top in tops:
                if top and top not in sys.stdlib_module_names \
                        and top not in ('__future__', own) and top not in local:
                    needed.setdefault(top, f'{where}:{node.lineno}')
    return needed


@pytest.mark.parametrize('package', PACKAGES)
def test_package_xml_declares_every_runtime_import(package):
    needed = _third_party([(m.rel, m.tree) for m in MODULES
                           if m.package == package and not m.offline], package)
    unknown = {t: where for t, where in needed.items() if t not in KEYS}
    assert not unknown, f'no package.xml key is known for {unknown}: add it to KEYS'
    declared = _declared(package)
    missing = {KEYS[t]: where for t, where in needed.items() if KEYS[t] not in declared}
    assert not missing, f'{package}/package.xml lacks exec_depend for {missing}'


@pytest.mark.parametrize('package', PACKAGES)
def test_package_xml_declares_every_test_import(package):
    # A test may import what the package runs with (exec_depend) or what only its tests need
    # (test_depend); the test folder's own helper modules (conftest, ...) are local.
    # A module a test file asks for with ``pytest.importorskip`` is optional there: without it
    # the test skips (bearing_sim's background test and bearing_features, which would be a
    # dependency cycle).
    files = sorted((ROOT / 'src' / package / 'test').rglob('*.py'))
    trees = [(f.relative_to(ROOT / 'src' / package).as_posix(),
              ast.parse(f.read_text(encoding='utf-8'), filename=str(f))) for f in files]
    needed = {}
    for where, tree in trees:
        optional = {_top(arg.value) for node in ast.walk(tree)
                    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                    and node.func.attr == 'importorskip'
                    for arg in node.args[:1] if isinstance(arg, ast.Constant)}
        for top, at in _third_party([(where, tree)], package,
                                    local={f.stem for f in files} | optional).items():
            needed.setdefault(top, at)
    unknown = {t: where for t, where in needed.items() if t not in KEYS}
    assert not unknown, f'no package.xml key is known for {unknown}: add it to KEYS'
    declared = _declared(package, ('depend', 'exec_depend', 'test_depend'))
    missing = {KEYS[t]: where for t, where in needed.items() if KEYS[t] not in declared}
    assert not missing, f'{package}/package.xml lacks test_depend for {missing}'
