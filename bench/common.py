"""
Helpers shared by the benchmark scripts.

Helpers shared by the benchmark scripts: statistics of repeated timings,
ratios of a figure against its peer, the machine description, /proc readings, JSON.

The machine the benchmarks run on is shared and noisy, so every figure is the median
of repeats with its min and max, and every speed figure is also given as a ratio
against its peer measured in the same run. Nothing here asserts a speed.
"""
import json
import math
import os
from pathlib import Path
import platform
import time

import numpy as np


def stats(values):
    """
    Median, min, max and count of ``values``.

    Returns
    -------
    dict
        ``{'median', 'min', 'max', 'n'}`` as plain floats / int. An empty input gives
        NaNs and ``n = 0``.

    """
    v = np.asarray(list(values), dtype=float).ravel()
    if v.size == 0:
        return {'median': math.nan, 'min': math.nan, 'max': math.nan, 'n': 0}
    return {'median': float(np.median(v)), 'min': float(v.min()), 'max': float(v.max()),
            'n': int(v.size)}


def timed(fn, repeats, warmup=True):
    """
    Wall time of ``fn()`` over ``repeats`` calls (after one untimed warm-up call).

    Returns
    -------
    timing : dict
        ``{'median_s', 'min_s', 'max_s', 'repeats'}``.
    out
        The value of the last call.

    """
    if warmup:
        fn()
    ts, out = [], None
    for _ in range(max(int(repeats), 1)):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    s = stats(ts)
    return {'median_s': s['median'], 'min_s': s['min'], 'max_s': s['max'], 'repeats': s['n']}, out


def ratio(num, den):
    """
    Ratio of two figures given as :func:`stats` dicts (or timing dicts of :func:`timed`).

    ``median`` is median(num) / median(den); ``min`` and ``max`` bracket every ratio of
    a repeat of one to a repeat of the other: min(num)/max(den) and max(num)/min(den).
    """
    def pick(d, k):
        return float(d[k] if k in d else d[f'{k}_s'])
    nm, nlo, nhi = pick(num, 'median'), pick(num, 'min'), pick(num, 'max')
    dm, dlo, dhi = pick(den, 'median'), pick(den, 'min'), pick(den, 'max')

    def div(a, b):
        return a / b if b else math.inf if a else math.nan
    return {'median': div(nm, dm), 'min': div(nlo, dhi), 'max': div(nhi, dlo)}


def fmt_range(s, spec='.3g', scale=1.0):
    """``'median [min–max]'`` of a stats/timing dict, each value times ``scale``."""
    def pick(k):
        return float(s[k] if k in s else s[f'{k}_s']) * scale
    return f'{pick("median"):{spec}} [{pick("min"):{spec}}–{pick("max"):{spec}}]'


def cpu_model():
    """CPU model name from /proc/cpuinfo (``platform.processor()`` elsewhere)."""
    try:
        for line in Path('/proc/cpuinfo').read_text().splitlines():
            if line.lower().startswith('model name'):
                return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or 'unknown'


def machine():
    """Describe what the numbers ran on: cores, CPU model, load average, memory, Python."""
    mem_kb = None
    try:
        for line in Path('/proc/meminfo').read_text().splitlines():
            if line.startswith('MemTotal:'):
                mem_kb = int(line.split()[1])
    except OSError:
        pass
    return {'nproc': os.cpu_count(), 'cpu_model': cpu_model(), 'load_avg': list(os.getloadavg()),
            'mem_total_mb': None if mem_kb is None else round(mem_kb / 1024),
            'python': platform.python_version(), 'platform': platform.platform(),
            'time_utc': time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}


def _stat_cpu_seconds(stat):
    """User + system CPU seconds in the text of a /proc ``stat`` file (after the name)."""
    fields = stat.rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def cpu_seconds(pid):
    """User + system CPU seconds of process ``pid`` (all its threads), from /proc/<pid>/stat."""
    return _stat_cpu_seconds(Path(f'/proc/{pid}/stat').read_text())


def thread_cpu_seconds(pid):
    """
    User + system CPU seconds of each thread of ``pid``, summed by thread name.

    Threads of one name (Fast DDS's ``dds.shm.*`` receivers, numba's workers) are added
    together; a thread that ended is missing.
    """
    out = {}
    for task in Path(f'/proc/{pid}/task').iterdir():
        try:
            stat = task.joinpath('stat').read_text()
        except OSError:
            continue                       # the thread ended while being read
        name = stat.split('(', 1)[1].rsplit(')', 1)[0]
        out[name] = out.get(name, 0.0) + _stat_cpu_seconds(stat)
    return out


def rss_mb(pid, key='VmRSS'):
    """Return the resident set size (``VmRSS``, or ``VmHWM`` for the peak) of ``pid`` in MB."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith(key + ':'):
            return int(line.split()[1]) / 1024.0
    return math.nan


def memory_mb(pid):
    """
    Memory of ``pid`` in MB: PSS, USS (private pages) and RSS from smaps_rollup; peak VmHWM.

    PSS splits each shared page among the processes that map it: the fair share of a
    process, which adds up over processes (RSS counts shared libraries in every one).
    """
    kb = {}
    for line in Path(f'/proc/{pid}/smaps_rollup').read_text().splitlines()[1:]:
        parts = line.split()
        if len(parts) >= 2 and parts[0].endswith(':') and parts[1].isdigit():
            kb[parts[0][:-1]] = int(parts[1])
    return {'pss_mb': kb.get('Pss', 0) / 1024.0,
            'uss_mb': (kb.get('Private_Clean', 0) + kb.get('Private_Dirty', 0)) / 1024.0,
            'rss_mb': kb.get('Rss', 0) / 1024.0, 'peak_rss_mb': rss_mb(pid, 'VmHWM')}


def _plain(o):
    if isinstance(o, dict):
        return {str(k): _plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_plain(v) for v in o]
    if isinstance(o, np.ndarray):
        return _plain(o.tolist())
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, Path):
        return str(o)
    if isinstance(o, float) and not math.isfinite(o):
        return None if math.isnan(o) else ('inf' if o > 0 else '-inf')
    return o


def write_json(path, obj):
    """Write ``obj`` as indented JSON (numpy values made plain, NaN as null); create folders."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + '.tmp')
    tmp.write_text(json.dumps(_plain(obj), indent=2))
    os.replace(tmp, path)
    return path
