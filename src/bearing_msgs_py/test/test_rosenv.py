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

"""Loopback-only environments and domain leases."""

import os
import subprocess
import sys

from bearing_msgs_py import rosenv
import pytest


def test_leases_are_unique_and_never_domain_zero():
    leases = [rosenv.DomainLease() for _ in range(20)]
    try:
        ids = [lease.domain_id for lease in leases]
        assert len(set(ids)) == len(ids)
        assert all(1 <= d <= 101 for d in ids)
    finally:
        for lease in leases:
            lease.release()


def test_a_lease_held_by_another_process_is_not_handed_out():
    code = ('import sys, time; from bearing_msgs_py.rosenv import DomainLease; '
            'l = DomainLease(); print(l.domain_id, flush=True); time.sleep(30)')
    child = subprocess.Popen([sys.executable, '-c', code], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    try:
        held = int(child.stdout.readline())
        # Offered only the held id, a lease must fail (others may be running tests too,
        # so this never grabs every free id).
        with pytest.raises(RuntimeError, match='no free ROS_DOMAIN_ID'):
            rosenv.DomainLease(exclude=[d for d in rosenv.DOMAIN_IDS if d != held])
        child.kill()
        child.wait()
        with rosenv.DomainLease(exclude=[d for d in rosenv.DOMAIN_IDS if d != held]) as lease:
            assert lease.domain_id == held   # released when its holder died
    finally:
        child.kill()
        child.wait()


def test_isolated_env_is_loopback_only():
    remote = {'ROS_STATIC_PEERS': '10.0.0.1', 'ROS_DISCOVERY_SERVER': '10.0.0.2:11811',
              'ROS_SUPER_CLIENT': 'TRUE'}
    os.environ.update(remote)
    try:
        env = rosenv.isolated_env(42, extra={'FOO': 1})
    finally:
        for name in remote:
            del os.environ[name]
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert env['ROS_DOMAIN_ID'] == '42' and env['FOO'] == '1'
    assert not set(remote) & set(env)


def test_orphan_shm_cleanup_keeps_files_in_use(tmp_path):
    orphan = tmp_path / 'fastrtps_port9999'
    orphan.write_bytes(b'x')
    busy = tmp_path / 'fastrtps_busy'
    busy.write_bytes(b'x')
    with open(busy, 'rb'):
        removed = rosenv.remove_orphan_shm(str(tmp_path))
    assert removed == ['fastrtps_port9999']
    assert busy.exists() and not orphan.exists()


def _requests(reply_on):
    """Return a ``send`` whose n-th request (1-based) alone gets a reply, and its futures."""
    from rclpy.task import Future
    sent = []

    def send():
        fut = Future()
        sent.append(fut)
        if len(sent) == reply_on:
            fut.set_result(f'reply {len(sent)}')
        return fut
    return send, sent


def test_a_request_whose_reply_was_lost_is_sent_again():
    send, sent = _requests(reply_on=3)
    spins = []
    assert rosenv.answer(send, lambda: spins.append(1), resend_after=0.05) == 'reply 3'
    assert len(sent) == 3 and sent[0].cancelled() and sent[1].cancelled()
    assert spins                      # the caller's executor was spun while it waited


def test_no_reply_at_all_is_a_timeout_error():
    send, sent = _requests(reply_on=0)
    with pytest.raises(TimeoutError, match='no reply'):
        rosenv.answer(send, timeout=0.3, resend_after=0.1)
    assert 2 <= len(sent) <= 4 and all(f.cancelled() for f in sent)
