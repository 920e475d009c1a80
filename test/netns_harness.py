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
A private LAN of Linux network namespaces for multi-host tests.

A switch namespace holds a bridge; each host namespace is joined to it by a veth pair
(made inside the switch namespace, then one end moved, so nothing is ever created in
the host's own namespace) and gets ``<subnet>.<n>/24``. No namespace has a link to the
host namespace, so no packet can leave them. Needs root (``ip netns``).
"""

import os
import shutil
import signal
import subprocess

# The three nodes of one bearing, each on a host of its own: small windows, so that two
# verdicts come within a minute.
NODES = {'sim': ('bearing_sim', 'simulator', ['-p', 'sample_rate_hz:=2000.0']),
         'feat': ('bearing_features', 'features', ['-p', 'window_s:=2.0']),
         'health': ('bearing_health', 'health',
                    ['-p', 'threshold_mode:=relative', '-p', 'baseline_s:=4.0',
                     '-p', 'debounce_windows:=1', '-p', 'model_path:=none'])}
# A subscriber to bearing/health (lines 'HEALTH <level> <message>') that also lists the
# topics it sees once a second ('TOPICS ...'); run with ``python -c MONITOR``.
MONITOR = r"""
import time, rclpy
from diagnostic_msgs.msg import DiagnosticStatus
from bearing_msgs_py import qos, topics
rclpy.init()
n = rclpy.create_node('netns_monitor')
n.create_subscription(DiagnosticStatus, topics.HEALTH,
                      lambda m: print('HEALTH',
                                      m.level[0] if isinstance(m.level, bytes) else m.level,
                                      m.message, flush=True),
                      qos.HEALTH_QOS)
n.create_timer(1.0, lambda: print('TOPICS', ' '.join(
    sorted(t for t, _ in n.get_topic_names_and_types())), flush=True))
try:
    rclpy.spin(n)
except BaseException:
    pass
"""


def ip(*args, check=True):
    """Run ``ip ARGS`` and return the completed process."""
    return subprocess.run(['ip', *args], capture_output=True, text=True, check=check)


def netns_unavailable():
    """Return why network namespaces cannot be made here, or None when they can."""
    if shutil.which('ip') is None:
        return 'no ip command'
    name = f'rbprobe{os.getpid()}'
    r = ip('netns', 'add', name, check=False)
    if r.returncode:
        return f'ip netns not permitted: {r.stderr.strip()}'
    ip('netns', 'del', name, check=False)
    return None


class Lan:
    """
    Host namespaces on one bridge, and the processes started in them; all removed on exit.

    Parameters
    ----------
    tag : str
        Short unique prefix of the namespace names (interface names hold 15 characters).
    subnet : str
        First three octets of the /24 the hosts get, in the order of ``hosts``.
    hosts : sequence of str
        Role names; each role's first two letters must differ.

    """

    def __init__(self, tag, subnet, hosts):
        self.switch = f'{tag}sw'
        self.ns = {role: f'{tag}{role[:2]}' for role in hosts}
        self.addr = {role: f'{subnet}.{i + 1}' for i, role in enumerate(hosts)}
        self.ports = [f'p{role[:2]}' for role in hosts]
        self._created = []
        self._procs = []

    def __enter__(self):
        try:
            self._add(self.switch)
            ip('-n', self.switch, 'link', 'add', 'br0', 'type', 'bridge')
            ip('-n', self.switch, 'link', 'set', 'br0', 'up')
            ip('-n', self.switch, 'link', 'set', 'lo', 'up')
            for (role, ns), port in zip(self.ns.items(), self.ports):
                self._add(ns)
                ip('-n', self.switch, 'link', 'add', port, 'type',
                   'veth', 'peer', 'name', 'eth0', 'netns', ns)
                ip('-n', self.switch, 'link', 'set', port, 'master', 'br0', 'up')
                ip('-n', ns, 'link', 'set', 'lo', 'up')
                ip('-n', ns, 'addr', 'add', f'{self.addr[role]}/24', 'dev', 'eth0')
                ip('-n', ns, 'link', 'set', 'eth0', 'up', 'multicast', 'on')
                ip('-n', ns, 'route', 'add', '224.0.0.0/4', 'dev', 'eth0')
        except BaseException:
            self.__exit__()
            raise
        return self

    def _add(self, ns):
        ip('netns', 'add', ns)
        self._created.append(ns)

    def start(self, role, cmd, env, log_path, private_shm=False):
        """
        Start ``cmd`` in ``role``'s namespace, output to ``log_path``; return the process.

        With ``private_shm`` the process gets a /dev/shm of its own (``ip netns exec``
        gives each process its own mount namespace), so no shared-memory transport can
        reach another process and all its DDS traffic must use the network.
        """
        if private_shm:
            cmd = ['sh', '-c', 'mount -t tmpfs bearing_shm /dev/shm && exec "$0" "$@"', *cmd]
        with open(log_path, 'wb') as log:
            proc = subprocess.Popen(['ip', 'netns', 'exec', self.ns[role], *cmd], env=env,
                                    stdout=log, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, start_new_session=True)
        self._procs.append(proc)
        return proc

    def counters(self, role):
        """Return ``(rx_packets, tx_packets, rx_bytes, tx_bytes)`` of ``role``'s eth0."""
        out = ip('netns', 'exec', self.ns[role], 'cat',
                 *(f'/sys/class/net/eth0/statistics/{c}'
                   for c in ('rx_packets', 'tx_packets', 'rx_bytes', 'tx_bytes'))).stdout
        return tuple(int(v) for v in out.split())

    def switch_links(self):
        """Return the sorted interface names of the switch namespace."""
        out = ip('-n', self.switch, '-o', 'link').stdout
        return sorted(ln.split(':')[1].strip().split('@')[0] for ln in out.splitlines())

    def stop(self, proc, timeout=10):
        """Stop one started process group: SIGINT, then SIGKILL after ``timeout`` s."""
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=5)

    def start_nodes(self, env, log_dir):
        """Start :data:`NODES` on the hosts of their roles (logs ``<role>.log``); return them."""
        from bearing_msgs_py import rosenv
        procs = []
        for role, (pkg, exe, params) in NODES.items():
            extra = ['-p', f'state_dir:={log_dir}'] if role == 'health' else []
            cmd = [*rosenv.executable_command(pkg, exe), '--ros-args', *params, *extra]
            procs.append(self.start(role, cmd, env, log_dir / f'{role}.log'))
        return procs

    def __exit__(self, *exc):
        for proc in self._procs:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGINT)
        for proc in self._procs:
            self.stop(proc)
        for ns in reversed(self._created):
            ip('netns', 'del', ns, check=False)
        self._created.clear()
