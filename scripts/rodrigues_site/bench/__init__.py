"""Benchmark rodrigues.exp / rodrigues.log against scipy.spatial.transform.Rotation.

Run as ``python -m rodrigues_site.bench`` (``make bench``; ``make bench QUICK=1`` for fewer
samples and repeats). It measures, in one process, on this machine, one job a module:

* `speed`: the cost per vector of exp and per matrix of log at every batch size N = 1 (one
  (3,) vector or (3, 3) matrix), 10, 100, ... 10^6, ours and scipy's in turns
  (`timing`: the median of several repeats, in CPU time of this process, so that other
  processes on a shared machine inflate it less than wall-clock time would; only the ratios
  ours / scipy are comparable between runs);
* `floor`: the floor numpy sets, two ways: the number of numpy calls one call of exp and of
  log makes at each N and the cost of that many of numpy's cheapest calls plus the one
  transcendental function the formula cannot do without; and the least kernels of `kernels`,
  timed in turns with ours and scipy's by `speed`;
* `half_turns`: log at exact half turns and near them (as scipy and rounding make the
  matrices, `samples.near_half_turns`, N = 5000) beside log of ordinary rotations, and how many
  per million of the near ones reach the exact sign test;
* `memory`: the peak extra memory of a batched call, as a multiple of its output's size;
* `accuracy`: the largest error per angle regime (`samples.regimes`), in units of float64
  eps, for ours and scipy, over 10^5 samples per regime, screened in long double
  (`rodrigues.reference.exp_long_double`, `log_long_double`) and the worst re-measured
  against the 60-digit mpmath reference;
* `report`: the tables as Markdown and the results as JSON.

Progress goes to stderr, one line a step; the tables to stdout; ``--output FILE`` also writes
everything (machine, date, versions, settings, the tables) as JSON: ``make bench`` writes
``docs/data/bench.json`` and ``docs/data/bench-tables.txt``, from which the site's
"Performance and accuracy" page and its figure are drawn. A full run takes several minutes,
most of it the long double screens and mpmath.
"""
