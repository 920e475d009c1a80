"""
Robustness with more than one host.

Robustness, more than one host: simulator, feature node and health
node each in its own Linux network namespace, talking DDS across veth pairs.

Topology (``netns_harness.Lan``; the host's own network is not touched): the three node
namespaces on one bridge, 10.213.7.1-3/24 (a test subnet of our own), with no link to the
host namespace, so nothing can leave them. Discovery is
``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET`` with the three addresses as static peers, and
Fast DDS is limited to UDPv4 (its shared-memory transport would otherwise carry the
data through /dev/shm, which network namespaces share, and bypass the network).

Needs root (``ip netns``); skipped with the reason otherwise.
"""

import os
import sys
import time

from bearing_msgs_py import rosenv
import netns_harness
import pytest

SUBNET = '10.213.7'


def test_three_nodes_in_three_network_namespaces_talk_dds_across_veths(tmp_path):
    why = netns_harness.netns_unavailable()
    if why:
        pytest.skip(why)
    tag = f'rb{os.getpid() % 100000}'
    with netns_harness.Lan(tag, SUBNET, netns_harness.NODES) as lan, \
            rosenv.DomainLease() as lease:
        env = rosenv.isolated_env(lease.domain_id, extra={
            'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET',
            'ROS_STATIC_PEERS': ';'.join(lan.addr.values()),
            'FASTDDS_BUILTIN_TRANSPORTS': 'UDPv4'})
        procs = lan.start_nodes(env, tmp_path)
        procs.append(lan.start('health', [sys.executable, '-c', netns_harness.MONITOR], env,
                               tmp_path / 'monitor.log'))
        before = {role: lan.counters(role) for role in lan.ns}
        deadline = time.monotonic() + 240
        verdicts = []
        while time.monotonic() < deadline:
            lines = (tmp_path / 'monitor.log').read_text(errors='replace').splitlines()
            verdicts = [ln for ln in lines if ln.startswith('HEALTH') and 'NIE' in ln]
            if len(verdicts) >= 2 or any(p.poll() is not None for p in procs):
                break
            time.sleep(1.0)
        after = {role: lan.counters(role) for role in lan.ns}
        dump = '\n'.join(f'--- {f.name}\n' + f.read_text(errors='replace')[-2000:]
                         for f in sorted(tmp_path.glob('*.log')))
        assert len(verdicts) >= 2, dump
        assert all(p.poll() is None for p in procs), dump
        # the data crossed the veths: every namespace sent and received packets
        for role in lan.ns:
            assert after[role][0] > before[role][0] and after[role][1] > before[role][1], (
                role, before, after)
        # and the samples themselves went over UDP, not shared memory: two 2 s windows at
        # 2 kHz are 8000 samples of 24 payload bytes each out of the simulator's namespace
        assert after['sim'][3] - before['sim'][3] > 8000 * 24, (before['sim'], after['sim'])
        # the switch namespace has only lo, the bridge and our three ports: no way out
        assert lan.switch_links() == sorted(['lo', 'br0', *lan.ports])
