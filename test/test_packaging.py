# SPDX-License-Identifier: Apache-2.0
"""What a ROS 2 system needs to take this package in: package.xml declares every dependency
with its rosdep key, the pip requirements hold what runs, every executable answers --help
without starting anything.

The rosdep keys are checked against rosdep's own data where a copy is at hand:
``TIPOVER_ROSDEP_YAML`` names rosdistro's ``rosdep/base.yaml``, ``rosdep/python.yaml`` and
``jazzy/distribution.yaml`` (``os.pathsep``-separated); without it that test skips, saying so.
"""

from __future__ import annotations

import ast
from collections import deque
from concurrent.futures import ThreadPoolExecutor
import functools
import importlib.metadata
import os
from pathlib import Path
import re
import subprocess
import sys
from typing import Any

import pytest

REPO = Path(__file__).resolve().parent.parent
PKG = REPO / 'tipover_monitor'
PY = sys.executable

# import name -> rosdep key, for what is not a ROS package (a ROS package's key is its name)
PY_KEYS = {
    'numpy': 'python3-numpy', 'scipy': 'python3-scipy', 'numba': 'python3-numba',
    'yaml': 'python3-yaml', 'matplotlib': 'python3-matplotlib', 'aiohttp': 'python3-aiohttp',
    'rosbags': 'python3-rosbags-pip', 'pytest': 'python3-pytest',
    'hypothesis': 'python3-hypothesis', 'sympy': 'python3-sympy', 'lxml': 'python3-lxml',
    'catkin_pkg': 'python3-catkin-pkg', 'mcap': 'mcap-ros2-support',
    'mcap_ros2': 'mcap-ros2-support', 'pinocchio': 'pinocchio',
    'domain_coordinator': 'domain_coordinator', 'distributed': 'python3-distributed',
    # backports.zstd and lz4 (the MCAP chunks' compressions) come with rosbags, which requires
    # them: the same key
    'backports': 'python3-rosbags-pip', 'lz4': 'python3-rosbags-pip',
}
# ROS packages that are not among the PyPI wheels here (or are this workspace's own)
ROS_NOT_HERE = {'launch', 'launch_ros', 'tf2_msgs', 'tipover_msgs'}
# imported, deliberately not in package.xml
UNDECLARED = {'playwright': 'no rosdep key; the browser tests skip without it (package.xml)'}
# declared, but not imported
NOT_IMPORTED = {
    'ros2launch': 'provides `ros2 launch` for launch/monitor.launch.py',
    'python3-pytest-timeout': 'pyproject.toml sets its `timeout` option',
    'python3-colcon-common-extensions': 'test_ament_layout.py runs colcon',
}
# in requirements/runtime.txt, not imported by the package
RUNTIME_NOT_IMPORTED = {
    'ros-jazzy-builtin-interfaces': 'tipover_msgs (built into the venv) holds its Time fields',
    'ros-jazzy-std-msgs': 'tipover_msgs (built into the venv) holds std_msgs/Header fields',
    'dask': 'tipover_campaign (campaigns on a distributed engine)',
}


def _imports(files: list[Path]) -> dict[str, set[str]]:
    """Top-level third-party module -> the files importing it (deferred imports too)."""
    out: dict[str, set[str]] = {}
    for f in files:
        for n in ast.walk(ast.parse(f.read_text(), filename=str(f))):
            names = ([a.name for a in n.names] if isinstance(n, ast.Import) else
                     [n.module] if isinstance(n, ast.ImportFrom) and n.level == 0 and n.module
                     else [])
            for name in names:
                top = name.split('.')[0]
                if top not in sys.stdlib_module_names and top != 'tipover_monitor':
                    out.setdefault(top, set()).add(str(f.relative_to(REPO)))
    return out


def _local_test_modules() -> set[str]:
    """Modules and packages of the test tree itself (put on sys.path by its conftests)."""
    return {p.stem for p in (REPO / 'test').rglob('*.py')} | {
        p.parent.name for p in (REPO / 'test').rglob('__init__.py')}


@functools.cache
def imports_at_run_time() -> dict[str, set[str]]:
    files = [p for p in PKG.rglob('*.py') if 'testing' not in p.relative_to(PKG).parts]
    return _imports(files + sorted((REPO / 'launch').glob('*.py')))


@functools.cache
def imports_of_tests() -> dict[str, set[str]]:
    files = list((REPO / 'test').rglob('*.py')) + list((PKG / 'testing').rglob('*.py'))
    local = _local_test_modules()
    return {k: v for k, v in _imports(files).items() if k not in local}


@functools.cache
def _all_distributions() -> dict[str, list[str]]:
    return dict(importlib.metadata.packages_distributions())


def _distributions(module: str) -> list[str]:
    return _all_distributions().get(module, [])


def is_ros(module: str) -> bool:
    return module in ROS_NOT_HERE or any(d.startswith('ros-') for d in _distributions(module))


def key_of(module: str) -> str:
    if is_ros(module):
        return module
    if module not in PY_KEYS:
        raise AssertionError(f'{module}: no rosdep key known; add it to package.xml and PY_KEYS')
    return PY_KEYS[module]


def _package(path: Path) -> Any:  # catkin_pkg.package.Package
    from catkin_pkg.package import parse_package

    return parse_package(path)


def _deps(kind: str) -> set[str]:
    return {d.name for d in getattr(_package(REPO / 'package.xml'), kind)}


def test_package_xml_valid() -> None:
    for path, name, build_type in [
        (REPO / 'package.xml', 'tipover_monitor', 'ament_python'),
        (REPO / 'msg_defs' / 'package.xml', 'tipover_msgs', 'ament_cmake'),
    ]:
        pkg = _package(path)  # validates strictly
        assert pkg.name == name
        assert pkg.package_format == 3
        assert pkg.get_build_type() == build_type


def test_every_run_import_is_an_exec_depend() -> None:
    declared = _deps('exec_depends')
    missing = {m: sorted(f) for m, f in imports_at_run_time().items() if key_of(m) not in declared}
    assert not missing, f'imported at run time, not an exec_depend of package.xml: {missing}'


def test_every_test_import_is_declared() -> None:
    declared = _deps('exec_depends') | _deps('test_depends')
    missing = {m: sorted(f) for m, f in imports_of_tests().items()
               if m not in UNDECLARED and key_of(m) not in declared}
    assert not missing, f'imported by the tests, not in package.xml: {missing}'


def test_every_declared_dependency_is_used() -> None:
    used = {key_of(m) for m in imports_at_run_time()} | {
        key_of(m) for m in imports_of_tests() if m not in UNDECLARED}
    unused = (_deps('exec_depends') | _deps('test_depends')) - used - set(NOT_IMPORTED)
    assert not unused, f'declared in package.xml, imported nowhere: {sorted(unused)}'
    stale = {k for k in NOT_IMPORTED if k in used}
    assert not stale, f'now imported, drop from NOT_IMPORTED: {stale}'


def test_interface_package_depends_on_what_its_messages_use() -> None:
    pkg = _package(REPO / 'msg_defs' / 'package.xml')
    build = {d.name for d in pkg.build_depends} | {d.name for d in pkg.buildtool_depends}
    run = {d.name for d in pkg.exec_depends}
    used = set()
    for msg in (REPO / 'msg_defs' / 'msg').glob('*.msg'):
        used |= set(re.findall(r'^\s*(\w+)/\w+', msg.read_text(), flags=re.M))
    assert used <= build & run, f'message packages used but not depended on: {used - build}'
    assert {'ament_cmake', 'rosidl_default_generators'} <= build
    assert 'rosidl_default_runtime' in run
    assert 'rosidl_interface_packages' in {g.name for g in pkg.member_of_groups}


def _rosdep_data() -> tuple[dict, set[str]]:
    paths = [p for p in os.environ.get('TIPOVER_ROSDEP_YAML', '').split(os.pathsep) if p]
    if not paths:
        pytest.skip('no copy of the rosdep database offline: set TIPOVER_ROSDEP_YAML to '
                    "rosdistro's rosdep/base.yaml, rosdep/python.yaml and jazzy/distribution.yaml "
                    '(on a ROS machine `rosdep check`, docs/integration.md, checks the same)')
    import yaml

    rules: dict = {}
    ros: set[str] = set()
    for p in paths:
        doc = yaml.safe_load(Path(p).read_text())
        if 'repositories' in doc:   # a rosdistro distribution file
            for name, repo in doc['repositories'].items():
                ros |= set(repo.get('release', {}).get('packages', [name]))
        else:
            rules.update(doc)
    return rules, ros


def test_rosdep_keys_resolve_on_ubuntu() -> None:
    rules, ros = _rosdep_data()
    ros.add('tipover_msgs')   # this workspace's own (msg_defs/)
    pkg = _package(REPO / 'package.xml')
    keys = {d.name for d in pkg.exec_depends + pkg.test_depends}
    keys |= {d.name for d in _package(REPO / 'msg_defs' / 'package.xml').build_depends}
    unresolved = sorted(k for k in keys if k not in ros
                        and not (isinstance(rules.get(k), dict) and 'ubuntu' in rules[k]))
    assert not unresolved, f'no Jazzy package nor rosdep rule for Ubuntu: {unresolved}'


def _requirements(path: Path) -> list[str]:
    names = []
    for line in path.read_text().splitlines():
        line = line.split('#')[0].strip()
        if line and not line.startswith('-'):
            names.append(_norm(re.split(r'[\[=<>~! ]', line)[0]))
    return names


def _norm(name: str) -> str:
    return re.sub(r'[-_.]+', '-', name).lower()


def _runtime_closure() -> set[str]:
    """requirements/runtime.txt and what it pulls in, from the `# via` notes of
    requirements/constraints.txt (the resolved set)."""
    children: dict[str, set[str]] = {}
    for line in (REPO / 'requirements' / 'constraints.txt').read_text().splitlines():
        m = re.match(r'([A-Za-z0-9_.-]+)==\S+\s+# via (.*)', line)
        if m:
            for parent in m.group(2).split(','):
                children.setdefault(_norm(parent.strip()), set()).add(_norm(m.group(1)))
    seen = set(_requirements(REPO / 'requirements' / 'runtime.txt'))
    todo = deque(seen)
    while todo:
        for c in children.get(todo.popleft(), ()):
            if c not in seen:
                seen.add(c)
                todo.append(c)
    return seen


def test_runtime_requirements_hold_what_runs() -> None:
    closure = _runtime_closure()
    missing = {}
    for module, files in imports_at_run_time().items():
        if module in ROS_NOT_HERE:   # built here (tipover_msgs) or not among the wheels
            continue
        dists = {_norm(d) for d in _distributions(module)}
        assert dists, f'{module} ({sorted(files)}) is not installed here'
        if not dists & closure:
            missing[module] = sorted(files)
    assert not missing, f'imported at run time, not installed by runtime.txt: {missing}'


def test_runtime_requirements_hold_only_what_runs() -> None:
    # ros-jazzy-<x> is the wheel that pins ros-<x>, the distribution holding the module
    imported = {_norm(d) for m in imports_at_run_time() for d in _distributions(m)}
    used = {r for r in _requirements(REPO / 'requirements' / 'runtime.txt')
            if r in imported or r.replace('ros-jazzy-', 'ros-', 1) in imported}
    extra = [r for r in _requirements(REPO / 'requirements' / 'runtime.txt')
             if r not in used and r not in RUNTIME_NOT_IMPORTED]
    assert not extra, f'in requirements/runtime.txt but not imported by the package: {extra}'
    stale = [r for r in RUNTIME_NOT_IMPORTED if r in imported]
    assert not stale, f'now imported, drop from RUNTIME_NOT_IMPORTED: {stale}'


# ------------------------------------------------------------------ --help of every executable
def console_scripts() -> dict[str, str]:
    """name -> 'module:function' from setup.py's entry_points."""
    tree = ast.parse((REPO / 'setup.py').read_text())
    for n in ast.walk(tree):
        if isinstance(n, ast.Dict) and any(isinstance(k, ast.Constant)
                                           and k.value == 'console_scripts' for k in n.keys):
            entries = ast.literal_eval(n.values[[k.value for k in n.keys  # type: ignore[union-attr]
                                                 ].index('console_scripts')])
            return dict(tuple(x.strip() for x in e.split('=', 1)) for e in entries)
    raise AssertionError('setup.py: no console_scripts')


def main_modules() -> list[str]:
    out = []
    for p in sorted(PKG.rglob('*.py')):
        if re.search(r"^if __name__ == ['\"]__main__['\"]:", p.read_text(), flags=re.M):
            out.append('.'.join(p.relative_to(REPO).with_suffix('').parts))
    return out


def _help_commands() -> dict[str, list[str]]:
    cmds = {}
    for name, target in console_scripts().items():
        module, func = target.split(':')
        cmds[name] = [PY, '-c', f'import sys; sys.argv[0] = {name!r}; from {module} import '
                      f'{func}; sys.exit({func}())', '--help']
    for module in main_modules():
        cmds[f'python -m {module}'] = [PY, '-m', module, '--help']
    return cmds


@pytest.fixture(scope='module')
def help_runs() -> dict[str, subprocess.CompletedProcess[str]]:
    # A ROS_DOMAIN_ID no node accepts: anything that starts ROS instead of printing help
    # exits 2 naming it.
    env = dict(os.environ, ROS_DOMAIN_ID='help-must-not-start-ros', MPLBACKEND='Agg')

    def run(cmd: list[str]) -> subprocess.CompletedProcess[str]:
        return subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=180,
                              cwd=REPO, check=False)

    cmds = _help_commands()
    with ThreadPoolExecutor(max_workers=4) as pool:
        return dict(zip(cmds, pool.map(run, cmds.values()), strict=True))


def test_console_scripts_are_the_nodes_and_tools() -> None:
    assert set(console_scripts()) >= {
        'simulator', 'predictor', 'warning', 'limiter', 'scenario_player', 'display',
        'markers', 'bag_record', 'bag_replay', 'bag_analyze', 'validation_report'}
    installed = {ep.name: ep.value for ep in importlib.metadata.entry_points(
        group='console_scripts') if ep.dist is not None and ep.dist.name == 'tipover_monitor'}
    assert installed == console_scripts(), 'installed entry points differ from setup.py ' \
        '(run scripts/bootstrap.sh)'


@pytest.mark.parametrize('name', sorted(_help_commands()))
def test_help_without_starting(help_runs: dict, name: str) -> None:
    r = help_runs[name]
    assert r.returncode == 0, f'{name} --help: exit {r.returncode}\n{r.stdout}\n{r.stderr}'
    assert 'usage' in r.stdout.lower(), f'{name} --help printed no usage:\n{r.stdout}'
    assert len(r.stdout.splitlines()) >= 3, f'{name} --help says too little:\n{r.stdout}'


@pytest.mark.parametrize('script', ['test', 'demo'])
def test_script_help_is_real_and_bootstraps_nothing(script: str, tmp_path: Path) -> None:
    venv = tmp_path / 'no-venv'
    env = dict(os.environ, TIPOVER_VENV=str(venv))
    for flag in ('--help', '-h'):
        r = subprocess.run([str(REPO / 'scripts' / script), flag], env=env, capture_output=True,
                           text=True, timeout=60, check=False)
        assert r.returncode == 0, r.stdout + r.stderr
        assert r.stdout.startswith(f'usage: scripts/{script}'), r.stdout
        assert '[bootstrap]' not in r.stdout + r.stderr and not venv.exists()
        for word in ('bootstrap', 'ROS_DOMAIN_ID', 'min'):
            assert word in r.stdout, f'scripts/{script} --help does not mention {word}'


def test_demo_script_help_shows_the_demo_options() -> None:
    r = subprocess.run([str(REPO / 'scripts' / 'demo'), '--help'], capture_output=True,
                       text=True, timeout=120, check=False,
                       env=dict(os.environ, TIPOVER_VENV=sys.prefix))
    assert r.returncode == 0, r.stdout + r.stderr
    assert '--out' in r.stdout, r.stdout   # python -m tipover_monitor.demo --help, appended
