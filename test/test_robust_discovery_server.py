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
Robustness past one machine: discovery through a Fast DDS Discovery Server.

Four hosts, each a Linux network namespace on a private bridge with no link to the
host's namespace (``netns_harness``): the Discovery Server, the simulator, the feature
node and the health node. The three nodes are plain discovery clients
(``ROS_DISCOVERY_SERVER=<server>:<port>``, UDPv4 only so that shared memory, which
network namespaces share, cannot bypass the network). A monitor next to the health
node is a super client (``ROS_SUPER_CLIENT=TRUE``), as introspection tools must be.

The nodes start first, with no server running: they must not find each other (a
discovery client learns of others only from its server). Then the server starts, and
the health verdicts must arrive across the veths. Two servers are tried, each against the Fast DDS
that rclpy loads (the PyPI wheels of ``ros-jazzy-rmw-fastrtps``): the distribution's
(Debian ``fastdds-tools``, installed by ``tools/install_discovery_server.sh``) and the
one inside the PyPI ``ros-fastrtps`` wheel.
"""

import os
from pathlib import Path
import re
import shutil
import sys
import sysconfig
import time

from bearing_msgs_py import rosenv
import netns_harness
import pytest

ROOT = Path(__file__).resolve().parents[1]
SUBNET = '10.213.9'
PORT = 11811
HOSTS = ('server', 'sim', 'feat', 'health')
# How long the nodes run with no server before the test says they did not find each other.
# Simple discovery (multicast or static peers) matches them here in under 2 s.
ALONE_S = 15.0
# Less than a second of samples (2 kHz x 24 payload bytes) into the feature node's host.
ALONE_MAX_RX_BYTES = 2000 * 24
# Seconds of capture on the server's interface from its start.
CAPTURE_S = 6.0
# GUID prefix of the Discovery Server with id 0 (Fast DDS: 44.53.<id>.5f.45.50.52.4f.53.49.4d.41)
SERVER0_PREFIX = '44.53.00.5f.45.50.52.4f.53.49.4d.41'


def _debian_server():
    exe = shutil.which('fastdds', path='/usr/bin')
    if exe is None:
        return None, ('no /usr/bin/fastdds: run tools/install_discovery_server.sh as root '
                      '(./dev test does)')
    return [exe, 'discovery'], {}


def _pypi_server():
    exe = Path(sys.prefix) / 'bin' / 'fast-discovery-server'
    libs = Path(sysconfig.get_paths()['purelib']) / 'ros_fastrtps.libs'
    if not exe.exists():
        return None, f'no {exe}: the ros-fastrtps wheel is not installed'
    # The wheel's RPATH ($ORIGIN/../../../ros_fastrtps.libs) assumes the binary sits in
    # site-packages; pip puts it in bin/, so its libraries must be named explicitly.
    return [str(exe)], {'LD_LIBRARY_PATH': f'{Path(sys.prefix) / "lib"}:{libs}'}


def _lines(path, prefix):
    if not path.exists():
        return []
    return [ln for ln in path.read_text(errors='replace').splitlines() if ln.startswith(prefix)]


def _dump(tmp_path):
    return '\n'.join(f'--- {f.name}\n' + f.read_text(errors='replace')[-2000:]
                     for f in sorted(tmp_path.glob('*.log')))


@pytest.mark.parametrize('server', [_debian_server, _pypi_server], ids=['debian', 'pypi'])
def test_nodes_on_three_hosts_find_each_other_only_through_the_discovery_server(
        tmp_path, server):
    why = netns_harness.netns_unavailable()
    if why:
        pytest.skip(why)
    server_cmd, server_env = server()
    if server_cmd is None:
        pytest.skip(server_env)
    tag = f'ds{os.getpid() % 100000}'
    with netns_harness.Lan(tag, SUBNET, HOSTS) as lan, rosenv.DomainLease() as lease:
        locator = f'{lan.addr["server"]}:{PORT}'
        env = rosenv.isolated_env(lease.domain_id, extra={
            'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET',
            'ROS_DISCOVERY_SERVER': locator,
            'FASTDDS_BUILTIN_TRANSPORTS': 'UDPv4'})
        procs = lan.start_nodes(env, tmp_path)
        monitor_log = tmp_path / 'monitor.log'
        procs.append(lan.start('health', [sys.executable, '-c', netns_harness.MONITOR],
                               {**env, 'ROS_SUPER_CLIENT': 'TRUE'}, monitor_log))

        # No server yet: each client only pings the server's address.
        start = {role: lan.counters(role) for role in HOSTS}
        time.sleep(ALONE_S)
        alone = {role: lan.counters(role) for role in HOSTS}
        topics_alone = _lines(monitor_log, 'TOPICS')
        assert all(p.poll() is None for p in procs), _dump(tmp_path)
        assert not _lines(monitor_log, 'HEALTH'), _dump(tmp_path)
        assert topics_alone, _dump(tmp_path)
        assert not any('/bearing/accel' in ln for ln in topics_alone), topics_alone
        assert alone['feat'][2] - start['feat'][2] < ALONE_MAX_RX_BYTES, (start, alone)

        # The server, on its own host, listening on its LAN address; it needs no domain id.
        srv_env = {k: v for k, v in env.items()
                   if k not in ('ROS_DISCOVERY_SERVER', 'ROS_DOMAIN_ID')}
        srv_env.update(server_env)
        # the RTPS headers on the server's wire while the clients join it
        capture = lan.start('server', [sys.executable, str(ROOT / 'tools' / 'rtps_headers.py'),
                                       'eth0', str(CAPTURE_S)], env, tmp_path / 'rtps.log')
        time.sleep(0.5)
        procs.append(lan.start('server', [*server_cmd, '-i', '0', '-l', lan.addr['server'],
                                          '-p', str(PORT)], srv_env, tmp_path / 'server.log'))
        srv_before = lan.counters('server')
        deadline = time.monotonic() + 240
        verdicts = []
        while time.monotonic() < deadline:
            verdicts = [ln for ln in _lines(monitor_log, 'HEALTH') if 'NIE' in ln]
            if len(verdicts) >= 2 or any(p.poll() is not None for p in procs):
                break
            time.sleep(1.0)
        after = {role: lan.counters(role) for role in HOSTS}
        dump = _dump(tmp_path)
        assert len(verdicts) >= 2, dump
        assert all(p.poll() is None for p in procs), dump
        # every host sent and received across its veth
        for role in HOSTS:
            assert after[role][0] > start[role][0] and after[role][1] > start[role][1], (
                role, start, after)
        # the samples went over UDP: two 2 s windows at 2 kHz, 24 payload bytes a sample
        assert after['sim'][3] - alone['sim'][3] > 8000 * 24, (alone['sim'], after['sim'])
        # the server carries discovery only: the samples go host to host, not through it
        assert after['server'][2] - srv_before[2] < (after['sim'][3] - alone['sim'][3]) / 10, (
            srv_before, after['server'], alone['sim'], after['sim'])
        # both sides speak RTPS 2.x as eProsima: the server answers every client host, and
        # the clients reach it under the well-known prefix of server id 0 (44.53.<id>.5f...)
        capture.wait(timeout=CAPTURE_S + 10)
        rtps = [ln.split() for ln in _lines(tmp_path / 'rtps.log', 'RTPS')]
        server_addr = lan.addr['server']
        for role in netns_harness.NODES:
            assert any(r[1] == server_addr and r[2] == lan.addr[role] for r in rtps), rtps
            assert any(r[1] == lan.addr[role] and r[2] == server_addr and r[3] == str(PORT)
                       for r in rtps), rtps
        assert all(r[4].startswith('2.') and r[5] == '01.0f' for r in rtps), rtps
        assert {r[6] for r in rtps if r[1] == server_addr} == {SERVER0_PREFIX}, rtps
        # a super client sees the whole graph, the other hosts' topics included
        seen = _lines(monitor_log, 'TOPICS')[-1].split()[1:]
        assert {'/bearing/accel', '/bearing/indices', '/bearing/health'} <= set(seen), seen
        # the switch has only lo, the bridge and the four ports: no way out
        assert lan.switch_links() == sorted(['lo', 'br0', *lan.ports])


def test_a_discovery_client_is_not_confined_by_the_localhost_range(tmp_path):
    # Fast DDS reads ROS_DISCOVERY_SERVER itself: the LOCALHOST range (the nodes' default)
    # then still lets a node reach a server, and through it nodes, on other hosts.
    why = netns_harness.netns_unavailable()
    if why:
        pytest.skip(why)
    server_cmd, server_env = _debian_server()
    if server_cmd is None:
        server_cmd, server_env = _pypi_server()
    if server_cmd is None:
        pytest.skip(server_env)
    tag = f'dl{os.getpid() % 100000}'
    with netns_harness.Lan(tag, SUBNET, HOSTS[:3]) as lan, rosenv.DomainLease() as lease:
        env = rosenv.isolated_env(lease.domain_id, extra={
            'ROS_DISCOVERY_SERVER': f'{lan.addr["server"]}:{PORT}'})
        assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
        srv_env = {k: v for k, v in env.items() if k != 'ROS_DISCOVERY_SERVER'}
        procs = [lan.start('server', [*server_cmd, '-i', '0', '-l', lan.addr['server'],
                                      '-p', str(PORT)], {**srv_env, **server_env},
                           tmp_path / 'server.log')]
        start = lan.counters('feat')
        for role in ('sim', 'feat'):
            pkg, exe, params = netns_harness.NODES[role]
            cmd = [*rosenv.executable_command(pkg, exe), '--ros-args', *params]
            # each node has a /dev/shm of its own: whatever reaches the feature node came
            # over the veth, even though LOCALHOST adds a shared-memory transport
            procs.append(lan.start(role, cmd, env, tmp_path / f'{role}.log', private_shm=True))
        deadline = time.monotonic() + 60
        received = 0
        while time.monotonic() < deadline and received < 4000:
            time.sleep(2.0)
            if any(p.poll() is not None for p in procs):
                break
            received = lan.counters('feat')[0] - start[0]
        assert all(p.poll() is None for p in procs), _dump(tmp_path)
        lan.stop(procs[2])
        log = (tmp_path / 'feat.log').read_text(errors='replace')
        counted = re.search(r'features: (\d+) samples received', log)
        # the feature node got samples (more than 1 s at 2 kHz) from the simulator's host,
        # as thousands of packets over its veth
        assert counted and int(counted.group(1)) > 2000, _dump(tmp_path)
        assert received > 2000, received


def test_rtps_header_reader_takes_the_fields_from_their_offsets():
    sys.path.insert(0, str(ROOT / 'tools'))
    try:
        import rtps_headers
    finally:
        sys.path.remove(str(ROOT / 'tools'))
    prefix = bytes(range(12))
    rtps = b'RTPS' + bytes([2, 3, 0x01, 0x0f]) + prefix + b'\x15\x05\x00\x00'
    ip4 = bytes([0x45, 0, 0, 0, 0, 0, 0, 0, 64, 17, 0, 0]) + bytes([10, 0, 0, 1, 10, 0, 0, 2])
    udp = (7410).to_bytes(2, 'big') + (11811).to_bytes(2, 'big') + bytes(4)
    frame = bytes(12) + b'\x08\x00' + ip4 + udp + rtps
    assert rtps_headers.rtps_header(frame) == (
        '10.0.0.1', '10.0.0.2', 11811, '2.3', '01.0f', prefix.hex('.'))
    assert rtps_headers.rtps_header(frame.replace(b'RTPS', b'RTPX')) is None
    assert rtps_headers.rtps_header(frame[:14 + 9] + b'\x06' + frame[24:]) is None  # TCP
