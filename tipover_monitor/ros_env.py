# SPDX-License-Identifier: Apache-2.0
"""Keep every ROS 2 process of this package on the loopback interface.

ROS-free (standard library only): safe to import before ``rclpy``.

- :func:`ensure_localhost` is called by every node ``main`` before ``rclpy.init``.
- :func:`child_env` builds the environment of a ROS 2 subprocess (tests, scripts).
- :func:`reserve_domain_id` hands out a ``ROS_DOMAIN_ID`` that no other cooperating process
  uses; it follows the port scheme of ``domain_coordinator`` (port 32768 + id held while
  reserved, bound on 127.0.0.1), so both coordinate with each other.
- ``python -m tipover_monitor.ros_env [--domain-id N] -- CMD ...`` runs CMD with such an
  environment and a reserved domain id.
"""

from collections.abc import Iterator, Mapping
import contextlib
import os
import random
import signal
import socket
import subprocess
import sys

LOCALHOST = 'LOCALHOST'
DISCOVERY_RANGE_VAR = 'ROS_AUTOMATIC_DISCOVERY_RANGE'
DOMAIN_ID_VAR = 'ROS_DOMAIN_ID'
RMW_IMPLEMENTATION = 'rmw_fastrtps_cpp'

# Largest ROS_DOMAIN_ID the ROS 2 docs consider safe on Linux.
MAX_DOMAIN_ID = 101
# domain_coordinator's scheme: a bound port PORT_BASE + id marks the id as in use.
PORT_BASE = 32768

# Variables that can make DDS talk to, or listen for, anything beyond loopback: static
# peers, discovery servers, DDS profile files (arbitrary locators), the deprecated
# ROS_LOCALHOST_ONLY (conflicts with the discovery range), and other middlewares' configs.
ESCAPE_VARS = (
    'ROS_STATIC_PEERS',
    'ROS_LOCALHOST_ONLY',
    'ROS_DISCOVERY_SERVER',
    'ROS_SUPER_CLIENT',
    'FASTRTPS_DEFAULT_PROFILES_FILE',
    'FASTDDS_DEFAULT_PROFILES_FILE',
    'FASTDDS_ENVIRONMENT_FILE',
    'FASTDDS_BUILTIN_TRANSPORTS',
    'RMW_FASTRTPS_USE_QOS_FROM_XML',
    'CYCLONEDDS_URI',
    'ZENOH_ROUTER_CONFIG_URI',
    'ZENOH_SESSION_CONFIG_URI',
    'ZENOH_CONFIG_OVERRIDE',
)

# Set by ros-wheels-bootstrapper for the venv it runs in; wrong for another venv's Python.
BOOTSTRAP_VARS = ('_ROS_WHEELS_BOOTSTRAP_COMPLETE', 'LD_LIBRARY_PATH')


def _check_domain_id(domain_id: int) -> int:
    if isinstance(domain_id, bool) or not isinstance(domain_id, int):
        raise TypeError(f'domain_id must be an int, got {type(domain_id).__name__}')
    if not 0 <= domain_id <= MAX_DOMAIN_ID:
        raise ValueError(f'domain_id must be in [0, {MAX_DOMAIN_ID}], got {domain_id}')
    return domain_id


def child_env(
    domain_id: int,
    base: Mapping[str, str] | None = None,
    *,
    foreign_python: bool = False,
) -> dict[str, str]:
    """Return the environment for a ROS 2 subprocess that stays on loopback.

    :param domain_id: the ``ROS_DOMAIN_ID`` of the child (0..101).
    :param base: environment to start from (default: ``os.environ``).
    :param foreign_python: drop the ros-wheels-bootstrapper variables, for a child that runs a
        Python from another venv.
    """
    env = dict(os.environ if base is None else base)
    for name in ESCAPE_VARS:
        env.pop(name, None)
    if foreign_python:
        for name in BOOTSTRAP_VARS:
            env.pop(name, None)
    env[DISCOVERY_RANGE_VAR] = LOCALHOST
    env[DOMAIN_ID_VAR] = str(_check_domain_id(domain_id))
    env['RMW_IMPLEMENTATION'] = RMW_IMPLEMENTATION
    env.setdefault('PYTHONUNBUFFERED', '1')
    return env


def ensure_localhost() -> bool:
    """Force this process's DDS discovery onto loopback; call before ``rclpy.init``.

    Sets ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` unless already so and removes the
    variables that could point DDS elsewhere. Returns True if it changed anything.
    """
    changed = False
    if os.environ.get(DISCOVERY_RANGE_VAR) != LOCALHOST:
        os.environ[DISCOVERY_RANGE_VAR] = LOCALHOST
        changed = True
    for name in ESCAPE_VARS:
        if name in os.environ:
            del os.environ[name]
            changed = True
    return changed


def _try_reserve(domain_id: int) -> socket.socket | None:
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        sock.bind(('127.0.0.1', PORT_BASE + domain_id))
    except OSError:
        sock.close()
        return None
    return sock


@contextlib.contextmanager
def reserve_domain_id(first: int | None = None) -> Iterator[int]:
    """Reserve a free ``ROS_DOMAIN_ID`` in 1..100 for the duration of the context."""
    start = random.randrange(100) if first is None else (first - 1) % 100
    for i in range(100):
        candidate = (start + i) % 100 + 1
        sock = _try_reserve(candidate)
        if sock is not None:
            break
    else:
        raise RuntimeError('no free ROS_DOMAIN_ID in 1..100')
    try:
        yield candidate
    finally:
        sock.close()


def stop_process_groups(procs: list[subprocess.Popen], grace: float = 5.0) -> bool:
    """Stop child process groups started with ``start_new_session=True``: SIGINT to each (the
    ROS 2 nodes shut down cleanly on it), SIGKILL to those still alive after ``grace`` s.
    Returns True if any had to be killed."""
    for p in procs:
        if p.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(p.pid, signal.SIGINT)
    killed = False
    for p in procs:
        try:
            p.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            killed = True
    return killed


def _run(argv: list[str]) -> int:
    domain: int | None = None
    if argv[:1] == ['--domain-id']:
        domain = int(argv[1])
        argv = argv[2:]
    if argv[:1] == ['--']:
        argv = argv[1:]
    if not argv:
        print(
            'usage: python -m tipover_monitor.ros_env [--domain-id N] -- CMD ...', file=sys.stderr
        )
        return 2
    with contextlib.ExitStack() as stack:
        if domain is None:
            domain = stack.enter_context(reserve_domain_id())
        # Own process group: a terminal Ctrl-C reaches the child once, through us.
        proc = subprocess.Popen(argv, env=child_env(domain), process_group=0)
        signal.signal(signal.SIGINT, lambda *_: proc.send_signal(signal.SIGINT))
        signal.signal(signal.SIGTERM, lambda *_: proc.send_signal(signal.SIGTERM))
        rc = proc.wait()
        return 128 - rc if rc < 0 else rc


if __name__ == '__main__':
    sys.exit(_run(sys.argv[1:]))
