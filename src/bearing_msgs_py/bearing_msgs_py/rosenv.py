# Copyright 2026 Bearing monitoring team
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Loopback-only ROS environments and node processes for tests, demos and benchmarks.

Every ROS process this project starts runs with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``
and a ``ROS_DOMAIN_ID`` of its own, leased through a lock file so that parallel runs
on one machine never hear each other.
"""

import fcntl
import os
from pathlib import Path
import random
import signal
import subprocess
import sys
import tempfile
import time

# Fast DDS maps a domain id to UDP ports 7400 + 250 * id; ids above 101 (Linux) collide
# with the ephemeral port range. 0 is everybody's default: never lease it.
DOMAIN_IDS = range(1, 102)
_LOCK_DIR = Path(tempfile.gettempdir()) / 'bearing_ros_domains'


class DomainLease:
    """A ROS_DOMAIN_ID held by this process until :meth:`release` (or exit)."""

    def __init__(self, exclude=()):
        _LOCK_DIR.mkdir(parents=True, exist_ok=True)
        candidates = [d for d in DOMAIN_IDS if d not in set(exclude)]
        random.shuffle(candidates)
        for domain_id in candidates:
            fd = os.open(_LOCK_DIR / f'{domain_id}.lock', os.O_CREAT | os.O_RDWR, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                continue
            self.domain_id, self._fd = domain_id, fd
            return
        raise RuntimeError('no free ROS_DOMAIN_ID: every id from 1 to 101 is leased')

    def release(self):
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()


def isolated_env(domain_id, extra=None):
    """Return a copy of ``os.environ`` for a loopback-only ROS process on ``domain_id``."""
    env = dict(os.environ)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['ROS_DOMAIN_ID'] = str(int(domain_id))
    # A discovery client reaches its server whatever the discovery range says (Fast DDS reads
    # ROS_DISCOVERY_SERVER itself): an inherited server address would leave loopback.
    for name in ('ROS_STATIC_PEERS', 'ROS_DISCOVERY_SERVER', 'ROS_SUPER_CLIENT'):
        env.pop(name, None)
    env['PYTHONUNBUFFERED'] = '1'
    if extra:
        env.update({k: str(v) for k, v in extra.items()})
    return env


def executable_command(package, executable):
    """
    Return the command that ``ros2 run package executable`` would run.

    The installed script under ``<prefix>/lib/<package>/`` when the package is
    installed (colcon), else the console-script entry point run by this interpreter.
    """
    try:
        from ament_index_python.packages import get_package_prefix
        script = Path(get_package_prefix(package)) / 'lib' / package / executable
        if script.exists():
            return [sys.executable, str(script)]
    except Exception:  # noqa: BLE001 - not installed: fall back to the source tree
        pass
    from importlib.metadata import entry_points
    for ep in entry_points(group='console_scripts'):
        if ep.name == executable and ep.value.split('.')[0] == package:
            module, func = ep.value.split(':')
            return [sys.executable, '-c',
                    f'import sys; from {module} import {func} as m; sys.exit(m())']
    raise FileNotFoundError(f'no executable {executable!r} in package {package!r}')


class NodeProcess:
    """
    A node started in its own process, the way ``ros2 run`` would, and stopped for sure.

    Output goes to ``log_path`` (a temporary file by default) so a failing test can show it.
    """

    def __init__(self, package, executable, args=(), env=None, log_path=None, module=None):
        if module:
            cmd = [sys.executable, '-c',
                   f'import sys; from {module} import main; sys.exit(main())']
        else:
            cmd = executable_command(package, executable)
        self.cmd = cmd + list(args)
        self.name = f'{package}/{executable}'
        if log_path is None:
            fd, log_path = tempfile.mkstemp(prefix=f'{executable}_', suffix='.log')
            os.close(fd)
        self.log_path = Path(log_path)
        self._log = open(self.log_path, 'wb')
        self.proc = subprocess.Popen(self.cmd, env=env, stdout=self._log, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, start_new_session=True)

    @property
    def pid(self):
        return self.proc.pid

    def alive(self):
        return self.proc.poll() is None

    def output(self):
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors='replace')

    def kill9(self):
        """End the process abruptly, as a power cut or the OOM killer would."""
        if self.alive():
            self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(timeout=10)
        self._log.close()

    def stop(self, timeout=10.0):
        """SIGINT (a Ctrl-C), then SIGTERM, then SIGKILL; return the exit code."""
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
            if not self.alive():
                break
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue
        self._log.close()
        return self.proc.returncode

    def wait_for_output(self, text, timeout=30.0):
        """Wait until ``text`` appears in the output; False on timeout or if the process died."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.output():
                return True
            if not self.alive():
                return text in self.output()
            time.sleep(0.1)
        return False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


def answer(send, spin=None, timeout=60.0, resend_after=10.0):
    """
    Return the reply to a service request, sending the request again while none came.

    rmw_fastrtps drops a reply when the server has not matched the client's reply reader
    within 100 ms (ros2/rmw_fastrtps#467), which a loaded machine makes likely even after
    ``wait_for_service`` succeeded; a request sent again then gets its reply.

    Parameters
    ----------
    send : callable
        ``send()`` sends the request and returns its rclpy ``Future``.
    spin : callable, optional
        ``spin()`` spins the client's executor once; None when another thread spins it.
    timeout, resend_after : float
        Seconds in all, and seconds without a reply before the request is sent again.

    Raises
    ------
    TimeoutError
        No reply within ``timeout``.

    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        fut = send()
        resend = min(deadline, time.monotonic() + resend_after)
        while not fut.done() and time.monotonic() < resend:
            if spin is None:
                time.sleep(0.05)
            else:
                spin()
        if fut.done():
            return fut.result()
        fut.cancel()
    raise TimeoutError(f'no reply to the service request in {timeout} s')


def remove_orphan_shm(shm_dir='/dev/shm'):
    """
    Remove Fast DDS shared-memory files that no living process has open or mapped.

    A node ended by SIGKILL cannot remove its segments; orderly exits do. Returns the
    removed names. Files in use by any process (ours or anybody's) are left alone.
    """
    shm = Path(shm_dir)
    names = list(shm.glob('*fastrtps*')) + list(shm.glob('*fastdds*'))
    if not names:
        return []
    in_use = set()
    for proc in Path('/proc').iterdir():
        if not proc.name.isdigit():
            continue
        try:
            for line in (proc / 'maps').read_text().splitlines():
                if str(shm) in line:
                    in_use.add(line.split(maxsplit=5)[-1])
            for fd in (proc / 'fd').iterdir():
                target = os.readlink(fd)
                if target.startswith(str(shm)):
                    in_use.add(target)
        except OSError:
            continue
    removed = []
    for path in names:
        # A port's lock file (…_el) guards its segment; keep pairs whose segment is in use.
        base = str(path)[:-3] if str(path).endswith('_el') else str(path)
        if str(path) in in_use or base in in_use:
            continue
        try:
            path.unlink()
            removed.append(path.name)
        except OSError:
            pass
    return removed
