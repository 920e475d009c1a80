#!/usr/bin/env python3
"""
Every benchmark figure in one command: one table, one JSON, and docs/benchmarks.md.

    python bench/run_all.py [--quick] [--out out/bench.json]
                            [--only sim features anfis dds pipeline bearings clock24 clock4
                                    block blockpp simbearings pronostia] [--reuse PART ...]

(``./dev bench`` runs this after installing requirements/bench.txt and building.) Each
part runs as its own process with ``--out`` JSON, so one part's JIT caches and memory
do not touch another's, and a part that fails is reported without ending the others:

* ``sim``      bench/bench_sim.py       simulator vs scipy solve_ivp RK45 at matched accuracy
* ``features`` bench/bench_features.py  indices per 10 s window; CD vs nolds.corr_dim; LLE vs
  nolds.lyap_r
* ``anfis``    bench/bench_anfis.py     diagnosis ANFIS training (hybrid vs plain GD) and inference
* ``dds``      bench/bench_dds.py       a bare publisher's CPU per sample message, reliable vs
  best effort
* ``pipeline`` bench/pipeline.py        the three nodes as processes at 6/12/24 kHz; bearings per
  machine
* ``bearings`` bench/bench_bearings_per_process.py  memory per added bearing when one feature
  and one health process serve N bearings (``--bearings``)
* ``clock24``  bench/sim_clock.py       one set at 24 kHz, per-sample, 10 back-to-back 60 s runs:
  how many carried (simulator within 0.5 s of the clock, feature intake lossless)
* ``clock4``   bench/sim_clock.py       4 sets at 6 kHz, per-sample, 10 back-to-back 60 s runs
* ``block``    bench/block_cpu.py       CPU per bearing with the block transport at 6 kHz, sets of
  1 to 48 bearings until one is not carried; the largest number carried and what stopped it
* ``blockpp``  bench/block_cpu.py       the same with the bearings sharing one process per node
  (``--bearings``), 1 to 64 bearings
* ``simbearings`` bench/sim_bearings.py  CPU and memory per bearing simulated in one process
* ``pronostia`` bench/block_pronostia.py  a PRONOSTIA record as 25.6 kHz blocks (2 axes) into
  the feature node at real time: lossless or not

The collected JSON (default ``out/bench.json``, out/ is git-ignored) holds the machine
(cores, CPU model, load average before and after), every part's full result and the
table; the table is printed and also written next to it as markdown (``.md``), and with a
dated note on the machine into the generated part of docs/benchmarks.md (below its marker line;
the hand-written text above it is kept; ``--docs ''`` leaves the file alone). Speed
figures are medians of repeats with [min–max], each with its peer measured in the same
run and the ratio; the machine is shared, so read them with the load average.
``--reuse`` puts parts measured by an earlier invocation (same ``--out``) into the table
without running them again, so that long parts can each wait for a quiet machine; the note
names them and when they ran.
"""
import argparse
import os
from pathlib import Path
import subprocess
import sys
import time

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from common import machine, ratio, write_json  # noqa: E402

PARTS = {
    # name: (script, full-run arguments, --quick arguments)
    'sim': ('bench_sim.py', [], ['--duration', '5', '--repeats', '3', '--ivp-duration', '0.5',
                                 '--ivp-repeats', '2', '--acc-duration', '0.25']),
    'features': ('bench_features.py', ['--repeats', '7'], ['--repeats', '2']),
    'anfis': ('bench_anfis.py', [], ['--quick']),
    'dds': ('bench_dds.py', [], ['--repeats', '1', '--seconds', '5']),
    'pipeline': ('pipeline.py', [], ['--quick']),
    'bearings': ('bench_bearings_per_process.py', [],
                 ['--counts', '1', '3', '--window-s', '2']),
    'clock24': ('sim_clock.py', ['--rate', '24000', '--sets', '1', '--runs', '10',
                                 '--duration', '60'],
                ['--rate', '24000', '--sets', '1', '--runs', '1', '--duration', '10',
                 '--window-s', '2']),
    'clock4': ('sim_clock.py', ['--rate', '6000', '--sets', '4', '--runs', '10',
                                '--duration', '60'],
               ['--rate', '6000', '--sets', '2', '--runs', '1', '--duration', '10',
                '--window-s', '2']),
    'block': ('block_cpu.py', ['--rate', '6000', '--sets', '1', '4', '8', '16', '24', '32', '48',
                               '--duration', '60'],
              ['--rate', '6000', '--sets', '1', '--duration', '10', '--window-s', '2']),
    'blockpp': ('block_cpu.py', ['--rate', '6000', '--per-process', '--sets', '1', '8', '16',
                                 '24', '32', '48', '64', '--duration', '60'],
                ['--rate', '6000', '--per-process', '--sets', '2', '--duration', '10',
                 '--window-s', '2']),
    'simbearings': ('sim_bearings.py', ['--bearings', '1', '8', '24', '--seconds', '30'],
                    ['--bearings', '1', '2', '--seconds', '3']),
    'pronostia': ('block_pronostia.py', ['--seconds', '60', '--window-s', '10'],
                  ['--seconds', '8', '--window-s', '2']),
}


def reused_part(name, workdir):
    """Return an earlier invocation's figures of part ``name`` (its JSON in ``workdir``)."""
    import json
    out = workdir / f'{name}.json'
    if not out.exists():
        raise SystemExit(f'--reuse {name}: no earlier result at {out}')
    res = json.loads(out.read_text())
    m = res.get('machine', {})
    return {'reused': True, 'returncode': 0, 'time_utc': m.get('time_utc'),
            'load_avg_start': m.get('load_avg'), 'result': res}


def run_part(name, quick, workdir, timeout):
    import json
    script, full, short = PARTS[name]
    out = workdir / f'{name}.json'
    if out.exists():
        out.unlink()
    cmd = [sys.executable, str(HERE / script), '--out', str(out)] + (short if quick else full)
    print(f'\n=== {name}: {" ".join(cmd[1:])}', flush=True)
    t0 = time.monotonic()
    load0 = list(os.getloadavg())
    try:
        code = subprocess.run(cmd, cwd=ROOT, timeout=timeout, env={
                              **os.environ, 'PYTHONUNBUFFERED': '1'}).returncode
    except subprocess.TimeoutExpired:
        code = 'timeout'
    info = {'command': cmd[1:], 'returncode': code, 'wall_s': time.monotonic() - t0,
            'load_avg_start': load0, 'load_avg_end': list(os.getloadavg())}
    if out.exists():
        info['result'] = json.loads(out.read_text())
    return info


# ------------------------------------------------------------------------------ table
def _r(s, spec='.3g', scale=1.0):
    if not s:
        return 'n/a'
    g = (lambda k: s[k] if k in s else s[f'{k}_s'])
    try:
        return (f'{g("median") * scale:{spec}} '
                f'[{g("min") * scale:{spec}}–{g("max") * scale:{spec}}]')
    except (KeyError, TypeError):
        return 'n/a'


def _met(ok):
    return 'n/a' if ok is None else ('**yes**' if ok else '**no**')


def sim_rows(res):
    rows = []
    for r in res['results']:
        rpm = r['speed_rpm']
        sim, ker, ivp = (r['simulate_speed_factor'], r['rk4_kernel_speed_factor'],
                         r['rk45_speed_factor'])
        rs, rk = ratio(sim, ivp), ratio(ker, ivp)
        goal = rpm == 1500.0
        rows.append({'item': '1 simulator', 'figure': f'{rpm:.0f} rpm: simulate() (RK4 + sensor), '
                                                      '× real time',
                     'measured': _r(sim, '.0f'), 'peer': 'solve_ivp RK45 rtol '
                                                         f'{r["rk45_rtol_matched"]:.2g}: '
                                                         f'{_r(ivp, ".2f")} × rt',
                     'ratio': _r(rs, '.0f'),
                     'goal': '≥ 100× rt, ≥ 200× RK45' if goal else '(goal at 1500 rpm)',
                     'met': _met(sim['median'] >= 100 and rs['median'] >= 200) if goal else ''})
        rows.append({'item': '1 simulator', 'figure': f'{rpm:.0f} rpm: RK4 kernel only, × real '
                                                      'time',
                     'measured': _r(ker, '.0f'), 'peer': 'error RK4 '
                                                         f'{r["err_rk4_vs_reference"]:.1e}, RK45 '
                                                         f'{r["err_rk45_vs_reference"]:.1e} (vs '
                                                         'DOP853 1e-12)',
                     'ratio': _r(rk, '.0f'), 'goal': '≥ 100× rt, ≥ 200× RK45' if goal else '',
                     'met': _met(ker['median'] >= 100 and rk['median'] >= 200) if goal else ''})
    return rows


def features_rows(res):
    rows = []
    pi = res['per_index']
    names = list(pi['healthy'])
    for n in names:
        h, f = pi['healthy'][n], pi.get('inner_small', {}).get(n)
        full = n.startswith('FULL')
        rows.append({'item': '2 indices', 'figure': f'{n} per 10 s window, s (healthy; inner '
                                                    'fault)',
                     'measured': f'{_r(h, ".3f")}; {_r(f, ".3f")}', 'peer': '', 'ratio': '',
                     'goal': '≤ 0.2 s' if full else '',
                     'met': (_met(max(h['median_s'], f['median_s'] if f else 0) <= 0.2)
                             if full else '')})
    for key, label in (('cd_vs_nolds', 'healthy'), ('cd_vs_nolds_fault', 'inner fault')):
        c = res[key]
        ours, nol = c['ours'], c['nolds_same_vectors_same_radii_lsq']
        rr = ratio(nol, ours)
        one = c.get('ours_one_thread')
        threads = f', {ours["threads"]} threads' if 'threads' in ours else ''
        rows.append({'item': '2 indices',
                     'figure': f'CD, {label}: {c["n_vectors"]} vectors × {c["dim"]}{threads}, s '
                               f'(value)',
                     'measured': f'{_r(ours, ".3f")} (CD {ours["value"]:.4f})',
                     'peer': f'nolds.corr_dim same vectors/radii: {_r(nol, ".2f")} (CD '
                             f'{nol["value"]:.4f}; {nol["value_without_self_matches"]:.4f} '
                             'without its self-matches)',
                     'ratio': _r(rr, '.1f'), 'goal': '≥ 10× faster',
                     'met': _met(rr['median'] >= 10)})
        if one:
            r1 = ratio(nol, one)
            rows.append({'item': '2 indices', 'figure': f'CD, {label}: the same on one thread, s',
                         'measured': _r(one, '.3f'), 'peer': 'nolds.corr_dim (one core), as above',
                         'ratio': _r(r1, '.1f'), 'goal': '≥ 10× faster',
                         'met': _met(r1['median'] >= 10)})
    lle = res['lle_vs_nolds']
    w, ro = lle['window']['ours_wolf'], lle['window']['nolds_lyap_r']
    rows.append({'item': '2 indices', 'figure': f'LLE (Wolf), {lle["poincare_points"]} Poincaré '
                                                'points, s (value)',
                 'measured': f'{_r(w, ".4f")} ({w["value_per_s"]:.2f} 1/s)',
                 'peer': f'nolds.lyap_r: {_r(ro, ".4f")} ({ro["value_per_s"]:.2f} 1/s)',
                 'ratio': _r(ratio(ro, w), '.1f'), 'goal': '', 'met': ''})
    h = lle['henon_reference_0.418']
    rows.append({'item': '2 indices', 'figure': 'LLE on Hénon (reference 0.418), s (value)',
                 'measured': f'{_r(h["ours_wolf"], ".4f")} ({h["ours_wolf"]["value"]:.3f})',
                 'peer': f'nolds.lyap_r: {_r(h["nolds_lyap_r"], ".4f")} '
                         f'({h["nolds_lyap_r"]["value"]:.3f})',
                 'ratio': _r(ratio(h['nolds_lyap_r'], h['ours_wolf']), '.1f'), 'goal': '',
                 'met': ''})
    return rows


def anfis_rows(res):
    hy, gd = res['train_hybrid'], res['train_gd']
    te_h, te_g = hy['test_errors'], gd['test_errors']
    return [
        {'item': '3 ANFIS', 'figure': f'training, {res["data"]["n_train"]} vectors, 20 epochs '
                                      '(hybrid), s',
         'measured': _r(hy, '.4f'),
         'peer': f'plain GD, 20 epochs: {_r(gd, ".4f")}; thesis (stated): < 1.2 s',
         'ratio': f'GD/hybrid {_r(res["ratio_gd_over_hybrid"], ".2f")}; thesis/ours '
                  f'{res["ratio_thesis_over_hybrid"]:.0f}',
         'goal': '≤ 0.3 s', 'met': _met(hy['median_s'] <= 0.3)},
        *([{'item': '3 ANFIS', 'figure': 'training, baseline-relative inputs, 3 bells per input '
                                         '(27 rules; the packaged model), 20 epochs, s',
            'measured': _r(res['train_relative'], '.4f'),
            'peer': f'test errors {res["train_relative"]["test_errors"]["false_alarms"]} + '
                    f'{res["train_relative"]["test_errors"]["false_gradings"]}',
            'ratio': '', 'goal': '≤ 0.3 s', 'met': _met(res['train_relative']['median_s'] <= 0.3)}]
          if 'train_relative' in res else []),
        {'item': '3 ANFIS', 'figure': f'test errors ({te_h["n"]} vectors): false alarms + false '
                                      'gradings',
         'measured': f'hybrid {te_h["false_alarms"]} + {te_h["false_gradings"]}',
         'peer': f'plain GD {te_g["false_alarms"]} + {te_g["false_gradings"]}', 'ratio': '',
         'goal': '', 'met': ''},
        {'item': '3 ANFIS', 'figure': 'inference per vector, µs (one at a time; in a batch)',
         'measured': f'{_r(res["predict_one_vector"], ".0f", 1e6)}; '
                     f'{_r(res["predict_batch_per_vector"], ".2f", 1e6)}',
         'peer': 'engine update per window (whole health step): '
                 f'{_r(res["engine_update_per_window"], ".2f", 1e3)} ms',
         'ratio': '', 'goal': '', 'met': ''},
        {'item': '3 prognosis', 'figure': 'remaining-life step per window past the onset, ms',
         'measured': _r(res.get('prognosis_step_per_window'), '.3f', 1e3),
         'peer': 'thesis engine update per window: '
                 f'{_r(res["engine_update_per_window"], ".2f", 1e3)} ms',
         'ratio': '', 'goal': '', 'met': ''},
    ]


def pipeline_rows(res):
    rows = []
    for r in res['rates']:
        if 'error' in r:
            rows.append({'item': '4 pipeline', 'figure': f'{r["sample_rate_hz"] / 1000:g} kHz: '
                                                         'FAILED',
                         'measured': r['error'][:200], 'met': _met(False)})
            continue
        s = r['sets'][0]
        rate = r['sample_rate_hz']
        lost = s['lost_in_span']
        intake_ok = s['intake_missing'] == 0 and lost == 0
        if rate <= 12000:
            goal = 'no loss' + (', 3 processes ≤ 1 core' if rate == 6000 else '')
            ok = s['carried'] and (r['cpu_cores_total'] <= 1.0 if rate == 6000 else True)
        else:
            # lossless intake counts only if the stream really ran at the rate
            achieved = (s.get('publish_rate_hz') or 0) >= 0.99 * rate
            goal, ok = 'feature intake lossless at the rate', intake_ok and achieved
        rows.append({'item': '4 pipeline', 'figure': f'{rate / 1000:g} kHz, {r["wall_s"]:.0f} s: '
                                                     'samples published / received / lost',
                     'measured': f'{s["published"]} / {s["received"]} / {lost} inside, '
                                 f'{s.get("undelivered_at_end")} at end '
                                 f'({s.get("not_received_at_start")} before the match at start)',
                     'peer': f'windows OK {s["windows_ok"]}/{s["windows"]}, health msgs '
                             f'{s["health_messages"]}, sim lag {s["sim_lag_ms"]} ms, achieved '
                             f'{(s.get("publish_rate_hz") or 0) / 1000:.2f} kHz',
                     'ratio': '', 'goal': goal, 'met': _met(ok)})
        p = s['processes']
        rows.append({'item': '4 pipeline', 'figure': f'{rate / 1000:g} kHz: CPU, cores (sim + '
                                                     'features + health)',
                     'measured': f'{r["cpu_cores_total"]:.2f} = {p["simulator"]["cpu_cores"]:.2f} '
                                 f'+ {p["features"]["cpu_cores"]:.2f} + '
                                 f'{p["health"]["cpu_cores"]:.3f}',
                     'peer': f'load avg {r["load_avg_end"][0]:.2f}', 'ratio': '', 'goal': '',
                     'met': ''})
        rows.append({'item': '4 pipeline', 'figure': f'{rate / 1000:g} kHz: latency window end → '
                                                     'health, s (of which features)',
                     'measured': f'{_r(s["latency_s"], ".2f")} '
                                 f'({_r(s["latency_features_s"], ".2f")})',
                     'peer': '', 'ratio': '', 'goal': '', 'met': ''})
    for r in res['scale']:
        n = r['n_sets']
        if 'error' in r:
            rows.append({'item': '5 scale', 'figure': f'{n} bearing set(s): FAILED',
                        'measured': r['error'][:200]})
            continue
        mem = {k: max(s['processes'][k]['rss_mb'] or 0 for s in r['sets'])
               for k in ('simulator', 'features', 'health')}
        rows.append({'item': '5 scale', 'figure': f'{n} bearing set(s) at '
                                                  f'{r["sample_rate_hz"] / 1000:g} kHz, '
                                                  f'{r["wall_s"]:.0f} s',
                     'measured': (('carried' if r['carried'] else 'NOT carried')
                                  + f'; CPU {r["cpu_cores_total"]:.2f} cores'),
                     'peer': 'RSS MB sim/features/health ' + '/'.join(f'{mem[k]:.0f}' for k in mem)
                             + f'; load {r["load_avg_end"][0]:.1f}',
                     'ratio': '', 'goal': '', 'met': ''})
    m = res.get('max_sets_carried')
    rows.append({'item': '5 scale', 'figure': 'bearings carried at 6 kHz without loss',
                 'measured': f'{m} ({res.get("scale_stopped_by")})', 'peer': '', 'ratio': '',
                 'goal': '≥ 4',
                 'met': _met(m is not None and m >= 4)})
    return rows


def dds_rows(res):
    per, rate = res['us_per_message'], res['args']['rate']
    return [{'item': '4 pipeline',
             'figure': 'one sample message, bare rclpy publisher → 1 subscriber at '
                       f'{rate / 1e3:g} kHz: publisher process CPU, µs (reliable, the contract)',
             'measured': _r(per['reliable'], '.1f'), 'peer': 'best effort, same depth: '
                                                             f'{_r(per["best_effort"], ".1f")}',
             'ratio': 'reliable/best effort ' + _r(res['reliable_over_best_effort'], '.1f'),
             'goal': '', 'met': ''}]


def bearings_rows(res):
    rows = []
    for r in res['runs']:
        n = r['n_bearings']
        if 'error' in r:
            rows.append({'item': '5 scale', 'figure': f'{n} bearing(s) per process: FAILED',
                         'measured': r['error'][:200]})
            continue
        f, h = r['fed']['features'], r['fed']['health']
        rows.append({'item': '5 scale',
                     'figure': f'{n} bearing(s) in one features + one health process: PSS / '
                               'USS, MB (features + health)',
                     'measured': f'{f["pss_mb"] + h["pss_mb"]:.0f} / '
                                 f'{f["uss_mb"] + h["uss_mb"]:.0f} '
                                 f'({f["pss_mb"]:.0f} + {h["pss_mb"]:.0f} PSS)',
                     'peer': f'windows OK {r["windows_ok"]}/{r["windows"]}, samples missing '
                             f'{r["missing"]}, exit codes {r["exit_codes"]}',
                     'ratio': '', 'goal': '', 'met': ''})
    per = res.get('per_added_pss_mb')
    if per:
        uss, one = res['per_added_uss_mb'], res['first_pair_pss_mb']
        pss = sum(per.values())
        first = sum(one.values())
        rows.append({'item': '5 scale', 'figure': 'memory per added bearing, bearings per '
                                                  'process: PSS (USS), MB (features + health)',
                     'measured': f'{pss:.1f} ({sum(uss.values()):.1f}) = '
                                 f'{per["features"]:.1f} + {per["health"]:.1f}',
                     'peer': f'a process pair of its own: {first:.0f} MB PSS',
                     'ratio': f'own pair / added {first / pss:.0f}' if pss > 0 else '',
                     'goal': '≤ 60 MB', 'met': _met(pss <= 60.0)})
    return rows


def _load(runs):
    """Give the load average (1 min) of runs: lowest at a start – highest at an end."""
    def one(v):                             # (1, 5, 15 min) or the 1 min figure alone
        return v[0] if isinstance(v, (list, tuple)) else v
    starts = [one(r['load_avg_start']) for r in runs if r.get('load_avg_start') is not None]
    ends = [one(r['load_avg_end']) for r in runs if r.get('load_avg_end') is not None]
    if not starts and not ends:
        return 'load n/a'
    return f'load {min(starts or ends):.1f}–{max(ends or starts):.1f}'


def _opt(v, spec):
    return 'n/a' if v is None else f'{v:{spec}}'


def clock_rows(res):
    """Build the rows of bench/sim_clock.py: how many back-to-back runs were carried."""
    a, runs = res['args'], res['runs']
    n_sets, rate, n = a.get('sets', 1), a['rate'], len(runs)
    carried = sum(1 for r in runs if r['carried'])
    need = -(-9 * a['runs'] // 10)                    # 9 of 10
    lags = ', '.join(_opt(r.get('sim_lag_ms'), '.0f') for r in runs)
    missing = sum(r.get('intake_missing') or 0 for r in runs)
    rates = [r['publish_rate_hz'] for r in runs if r.get('publish_rate_hz')]
    errors = [r['error'] for r in runs if r.get('error')]
    return [{'item': '5 scale',
             'figure': f'{n_sets} bearing set(s) at {rate / 1000:g} kHz, per-sample, {n} × '
                       f'{a["duration"]:g} s back to back: runs carried (simulator within '
                       '0.5 s of the clock, feature intake lossless)',
             'measured': f'{carried} of {n} runs (goal 9 of 10)',
             'peer': f'worst simulator lag per run, ms: {lags}; samples missing in the intake '
                     f'{missing}; lowest achieved '
                     f'{_opt(min(rates) / 1000 if rates else None, ".2f")} kHz; {_load(runs)}'
                     + (f'; {len(errors)} run(s) failed: {errors[0][:120]}' if errors else ''),
             'ratio': '', 'goal': '≥ 9 of 10 runs',
             # fewer than 10 runs (--quick) cannot show 9 of 10
             'met': _met(carried >= need) if n >= 10 else 'n/a'}]


def block_rows(res):
    """Build the rows of bench/block_cpu.py: CPU per bearing, bearings carried (blocks)."""
    a, rows = res['args'], []
    rate = a['rate']
    layout = ('bearings per process: one simulator, features and health process'
              if a.get('per_process') else 'one process per node per bearing')
    for r in res['runs']:
        n = r['n_sets']
        if 'error' in r:
            rows.append({'item': '5 scale', 'figure': f'block transport, {n} bearing set(s): '
                                                      'FAILED',
                         'measured': r['error'][:200], 'met': _met(False)})
            continue
        c, p = r['cpu_cores_per_set'], r['cpu_cores_per_process']
        rows.append({'item': '5 scale',
                     'figure': f'block transport ({a["block_size"]} samples a block), {n} '
                               f'bearing set(s) at {rate / 1000:g} kHz, {a["duration"]:g} s, '
                               f'{layout}: CPU per bearing, cores (sim + features + health)',
                     'measured': f'{_r(c, ".3f")} = {p["simulator"]["median"]:.3f} + '
                                 f'{p["features"]["median"]:.3f} + {p["health"]["median"]:.3f}',
                     'peer': f'carried {r["sets_carried"]}/{n}, windows OK {r["windows_ok"]}/'
                             f'{r["windows"]}, missing {r["intake_missing"]}, worst lag '
                             f'{r["sim_lag_ms_max"]:.0f} ms; total {r["cpu_cores_total"]:.2f} '
                             f'cores, RSS {(r.get("rss_mb_total") or 0) / 1024:.1f} GB; '
                             f'{_load([r])}',
                     'ratio': '', 'goal': '≤ 0.05 core per bearing, carried',
                     # a CPU figure of bearings that were not carried is no answer
                     'met': _met(r['carried'] and c['median'] <= 0.05)})
    m = res.get('max_sets_carried')
    rows.append({'item': '5 scale',
                 'figure': f'block transport at {rate / 1000:g} kHz: bearings carried with '
                           f'every window OK ({layout})',
                 'measured': f'{m} (tried {", ".join(str(r["n_sets"]) for r in res["runs"])})',
                 'peer': f'stopped by: {res.get("stopped_by", "n/a")}', 'ratio': '',
                 'goal': '≥ 24', 'met': _met(m is not None and m >= 24)})
    return rows


def simbearings_rows(res):
    """Build the rows of bench/sim_bearings.py: bearings simulated in one process."""
    a, rows = res['args'], []
    for r in res['runs']:
        n = r['bearings']
        lags = r.get('final_lag_ms') or []
        rows.append({'item': '5 scale',
                     'figure': f'{n} bearing(s) simulated in one simulator process '
                               f'({a["transport"]}, {a["rate"] / 1000:g} kHz, {a["seconds"]:g} s, '
                               'no subscriber): CPU, cores; RSS, MB',
                     'measured': f'{r["cpu_cores"]:.3f} ({r["cpu_cores"] / n:.3f} per bearing); '
                                 f'{r["rss_mb"]:.0f} MB'
                                 + (f' ({r["pss_mb"]:.0f} PSS)' if 'pss_mb' in r else ''),
                     'peer': f'worst final lag {_opt(max(lags) if lags else None, ".0f")} ms; '
                             f'{_load([r])}',
                     'ratio': '', 'goal': '', 'met': ''})
    per = res.get('rss_mb_per_added_bearing')
    if per is not None:
        pss, uss = res.get('pss_mb_per_added_bearing'), res.get('uss_mb_per_added_bearing')
        rows.append({'item': '5 scale', 'figure': 'memory per added simulated bearing, one '
                                                  'simulator process: RSS (PSS, USS), MB',
                     'measured': f'{per:.1f} ({_opt(pss, ".1f")}, {_opt(uss, ".1f")})',
                     'peer': '', 'ratio': '',
                     'goal': '(≤ 60 MB with features + health: see below)', 'met': ''})
    return rows


def pronostia_rows(res):
    """Build the row of bench/block_pronostia.py: 25.6 kHz blocks into the feature node."""
    fig = (f'blocks at {res["sample_rate_hz"] / 1000:g} kHz, 2 axes (PRONOSTIA '
           f'{Path(res["args"]["record"]).stem}, real time) into the feature node: samples '
           'published / received / missing')
    if 'error' in res:
        return [{'item': '5 scale', 'figure': fig, 'measured': res['error'][:200],
                 'goal': 'lossless', 'met': 'n/a'}]
    r = res['run']
    return [{'item': '5 scale', 'figure': fig + f', {r["stream_s"]:.0f} s',
             'measured': f'{r["published"]} / {r["received"]} / {r["missing"]}',
             'peer': f'windows OK {r["windows_ok"]}/{r["windows"]} (complete windows '
                     f'{r["windows_expected"]}); feature node {r["feature_cpu_cores"]:.2f} '
                     f'cores; publisher late ≤ {r["publisher_late_ms_max"]:.0f} ms; '
                     f'{_load([r])}',
             'ratio': '', 'goal': 'lossless', 'met': _met(r['lossless'])}]


def memory_per_bearing_rows(parts):
    """Add up the memory per added bearing: simulator + features + health."""
    sim = (parts.get('simbearings') or {}).get('result') or {}
    fh = (parts.get('bearings') or {}).get('result') or {}
    # PSS where the simulator's part has it (older results: RSS)
    kind = 'PSS' if 'pss_mb_per_added_bearing' in sim else 'RSS'
    per_sim = sim.get(f'{kind.lower()}_mb_per_added_bearing')
    per_fh = fh.get('per_added_pss_mb')
    if per_sim is None or not per_fh:
        return []
    total = per_sim + sum(per_fh.values())
    return [{'item': '5 scale',
             'figure': f'memory per added bearing, bearings per process: simulator ({kind}) + '
                       'features + health (PSS), MB',
             'measured': f'{total:.1f} = {per_sim:.1f} + {per_fh["features"]:.1f} + '
                         f'{per_fh["health"]:.1f}',
             'peer': 'simulator: bench/sim_bearings.py; features, health: '
                     'bench/bench_bearings_per_process.py (same run)',
             'ratio': '', 'goal': '≤ 60 MB', 'met': _met(total <= 60.0)}]


BUILDERS = {'sim': sim_rows, 'features': features_rows, 'anfis': anfis_rows, 'dds': dds_rows,
            'pipeline': pipeline_rows, 'bearings': bearings_rows, 'clock24': clock_rows,
            'clock4': clock_rows, 'block': block_rows, 'blockpp': block_rows,
            'simbearings': simbearings_rows, 'pronostia': pronostia_rows}
COLS = ('item', 'figure', 'measured', 'peer', 'ratio', 'goal', 'met')
HEAD = ('item', 'figure', 'measured: median [min–max]',
        'peer, same run', 'ours × faster than peer', 'goal', 'met')


def markdown(rows):
    lines = ['| ' + ' | '.join(HEAD) + ' |', '|' + '---|' * len(HEAD)]
    for r in rows:
        lines.append('| ' + ' | '.join(str(r.get(c, '')).replace('|', '/') for c in COLS) + ' |')
    return '\n'.join(lines)


def build_table(parts):
    rows = []
    for name, info in parts.items():
        res = info.get('result')
        if res is None:
            rows.append({'item': name, 'figure': 'FAILED',
                        'measured': f'return code {info["returncode"]}'})
            continue
        try:
            rows += BUILDERS[name](res)
        except (KeyError, TypeError, IndexError, ValueError) as exc:
            rows.append({'item': name, 'figure': 'table row failed',
                        'measured': f'{type(exc).__name__}: {exc}'})
    try:
        rows += memory_per_bearing_rows(parts)
    except (KeyError, TypeError, ValueError) as exc:
        rows.append({'item': 'memory', 'figure': 'table row failed',
                     'measured': f'{type(exc).__name__}: {exc}'})
    return rows


DOCS_MARKER = '<!-- generated by bench/run_all.py from here on: do not edit below this line -->'


def machine_note(m, quick, wall_s):
    """One dated paragraph on what the numbers ran on (the machine is shared: read the load)."""
    mem = 'n/a' if m.get('mem_total_mb') is None else f'{m["mem_total_mb"] / 1024:.0f} GB'
    load = (lambda xs: ' / '.join(f'{x:.2f}' for x in xs))
    return (f'{m["time_utc"]}, {"--quick" if quick else "full run"} of {wall_s / 60:.1f} min: '
            f'{m["nproc"]} cores ({m["cpu_model"]}), {mem} memory, Python {m["python"]}, '
            f'{m["platform"]}; load average (1 / 5 / 15 min) {load(m["load_avg_start"])} at the '
            f'start, {load(m["load_avg_end"])} at the end.')


def write_docs(path, note, table):
    """Replace the generated part of ``path`` (below DOCS_MARKER), keeping the text above it."""
    old = path.read_text() if path.exists() else '# Benchmarks\n\n'
    head = old.split(DOCS_MARKER)[0].rstrip('\n') + '\n\n'
    path.write_text(f'{head}{DOCS_MARKER}\n\n## Last run\n\n{note}\n\n{table}\n')


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--out', type=Path, default=ROOT / 'out' / 'bench.json')
    ap.add_argument('--quick', action='store_true',
                    help='shorter runs (20 s pipeline runs, fewer repeats)')
    ap.add_argument('--only', nargs='+', choices=list(PARTS), default=list(PARTS))
    ap.add_argument('--timeout', type=float, default=3600.0, help='per part, s')
    ap.add_argument('--reuse', nargs='+', choices=list(PARTS), default=[],
                    help='parts not run again: their figures from an earlier invocation with '
                         'the same --out (the note says when they ran)')
    ap.add_argument('--docs', default=str(ROOT / 'docs' / 'benchmarks.md'),
                    help="markdown file whose generated part gets the table ('' = none)")
    a = ap.parse_args(argv)
    work = a.out.parent / (a.out.stem + '_parts')
    work.mkdir(parents=True, exist_ok=True)
    m0 = machine()
    t0 = time.monotonic()
    parts = {name: (reused_part(name, work) if name in a.reuse
                    else run_part(name, a.quick, work, a.timeout))
             for name in dict.fromkeys(a.only + a.reuse)}
    rows = build_table(parts)
    load0 = m0.pop('load_avg')
    m = {**m0, 'load_avg_start': load0, 'load_avg_end': list(os.getloadavg())}
    out = {'benchmark': 'all figures', 'quick': a.quick, 'machine': m,
           'wall_s': time.monotonic() - t0,
           'table': rows, 'parts': parts}
    write_json(a.out, out)
    md = markdown(rows)
    head = (f'{m["nproc"]} cores, {m["cpu_model"]}, {m["mem_total_mb"]} MB; load average (1/5/15 '
            f'min) {" / ".join(f"{x:.2f}" for x in m["load_avg_start"])} at start, '
            f'{" / ".join(f"{x:.2f}" for x in m["load_avg_end"])} at end; {m["time_utc"]}; '
            f'{"--quick" if a.quick else "full run"}, {out["wall_s"] / 60:.1f} min')
    a.out.with_suffix('.md').write_text(head + '\n\n' + md + '\n')
    print('\n' + head + '\n\n' + md)
    print(f'\nJSON: {a.out}\nmarkdown: {a.out.with_suffix(".md")}')
    if a.docs:
        note = machine_note(m, a.quick, out['wall_s'])
        earlier = [f'{n} at {i["time_utc"]}' for n, i in parts.items() if i.get('reused')]
        if earlier and len(earlier) == len(parts):
            note = (f'{m["time_utc"]}: the table rebuilt from earlier invocations, nothing '
                    f'measured now ({m["nproc"]} cores, {m["cpu_model"]}); measured: '
                    + ', '.join(earlier) + '. The load over each part is in its rows.')
        elif earlier:
            note += (' Measured in an earlier invocation (load average at its start in its '
                     'rows): ' + ', '.join(earlier) + '.')
        write_docs(Path(a.docs), note, md)
        print(f'docs: {a.docs}')
    failed = [n for n, i in parts.items() if i['returncode'] != 0]
    if failed:
        print(f'parts that failed: {failed}')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
