// The library's numbers in the browser: ports of rodrigues.error (truncation_error,
// lagrange_bound, terms_needed), rodrigues.series (euler_partial_sums) and
// rodrigues.closed_form.rotate, in float64, with the library's formulas in the library's order
// of operations. tests/site/test_interactive.py holds every function here against the library,
// and tests/site/test_double_double_port.py the double-double ones bit for bit.
// JavaScript numbers are IEEE float64 like numpy's, so exact operations in the same order give
// the same bits; Math.sin and Math.cos may differ from numpy's in the last bit.
(function () {
  "use strict";

  // Veltkamp's splitting constant for float64, 2^27 + 1 (_double_double.py's SPLIT).
  const SPLIT = 134217729.0;
  // A tail is complete once what is left is below 2^-110 of it (error.py's _TAIL_STOP).
  const TAIL_STOP = 2 ** -110;
  // Exponents are clipped to +-2^16 before the final scaling (error.py's _EXP_CLIP).
  const EXP_CLIP = 1 << 16;
  // The largest angle terms_needed accepts (error.py's TERMS_NEEDED_MAX_ANGLE).
  const TERMS_NEEDED_MAX_ANGLE = 1e4;
  // Below this angle sin(phi/2)/phi is 1/2 to rounding (closed_form.py's _TINY).
  const TINY = 2 ** -27;

  const bits = new DataView(new ArrayBuffer(8));

  // C's frexp: x = m 2^e with |m| in [1/2, 1); frexp(0) = [0, 0].
  function frexp(x) {
    if (x === 0 || !Number.isFinite(x)) {
      return [x, 0];
    }
    let scale = 0;
    bits.setFloat64(0, x);
    let high = bits.getUint32(0);
    if (((high >>> 20) & 0x7ff) === 0) {
      // subnormal: bring it into the normal range first (exact)
      bits.setFloat64(0, x * 2 ** 64);
      high = bits.getUint32(0);
      scale = -64;
    }
    const e = ((high >>> 20) & 0x7ff) - 1022 + scale;
    bits.setUint32(0, (high & 0x800fffff) | (1022 << 20));
    return [bits.getFloat64(0), e];
  }

  // 2^n for the normal exponents n = -1022..1023, each exact (a table: Math.pow is slower).
  const POW2 = new Float64Array(2046);
  POW2[1022] = 1.0;
  for (let n = 1; n <= 1023; n++) {
    POW2[1022 + n] = POW2[1021 + n] * 2.0;
  }
  for (let n = 1; n <= 1022; n++) {
    POW2[1022 - n] = POW2[1023 - n] * 0.5;
  }
  const TWO_1023 = POW2[2045];
  const TWO_M969 = POW2[1022 - 969];

  // C's ldexp, correctly rounded (musl's scalbn): the steps stay exact until the last one.
  function ldexp(x, n) {
    let y = x;
    if (n > 1023) {
      y *= TWO_1023;
      n -= 1023;
      if (n > 1023) {
        y *= TWO_1023;
        n -= 1023;
        if (n > 1023) {
          n = 1023;
        }
      }
    } else if (n < -1022) {
      // stop 53 binades above the subnormals, so that only the last product rounds
      y *= TWO_M969;
      n += 1022 - 53;
      if (n < -1022) {
        y *= TWO_M969;
        n += 1022 - 53;
        if (n < -1022) {
          n = -1022;
        }
      }
    }
    return y * POW2[n + 1022];
  }

  // --- double-double arithmetic (rodrigues._double_double; held to it bit for bit by ---------
  // tests/site/test_double_double_port.py)

  function twoSum(a, b) {
    const s = a + b;
    const bb = s - a;
    return [s, a - (s - bb) + (b - bb)];
  }

  function quickTwoSum(a, b) {
    const s = a + b;
    return [s, b - (s - a)];
  }

  function split(a) {
    const c = SPLIT * a;
    const hi = c - (c - a);
    return [hi, a - hi];
  }

  function twoProd(a, b) {
    const p = a * b;
    const [ah, al] = split(a);
    const [bh, bl] = split(b);
    return [p, ah * bh - p + ah * bl + al * bh + al * bl];
  }

  function ddAdd(a, b) {
    let [s, e] = twoSum(a[0], b[0]);
    const [t, f] = twoSum(a[1], b[1]);
    [s, e] = quickTwoSum(s, e + t);
    return quickTwoSum(s, e + f);
  }

  function ddNeg(a) {
    return [-a[0], -a[1]];
  }

  function ddMul(a, b) {
    const [p, e] = twoProd(a[0], b[0]);
    return quickTwoSum(p, e + (a[0] * b[1] + a[1] * b[0]));
  }

  function ddMulD(a, b) {
    const [p, e] = twoProd(a[0], b);
    return quickTwoSum(p, e + a[1] * b);
  }

  function ddDivD(a, b) {
    const q1 = a[0] / b;
    const [p, e] = twoProd(q1, b);
    const r = a[0] - p - e + a[1];
    return quickTwoSum(q1, r / b);
  }

  function ddLdexp(a, e) {
    return [ldexp(a[0], e), ldexp(a[1], e)];
  }

  // sqrt(scale^2 (re^2 + im^2)) rounded once (scale = 1 when null).
  function ddAbsToFloat(re, im, scale) {
    let q = ddAdd(ddMul(re, re), ddMul(im, im));
    if (scale) {
      q = ddMul(q, ddMul(scale, scale));
    }
    const s0 = Math.sqrt(q[0]);
    const safe = s0 > 0 ? s0 : 1.0;
    const [p, e] = twoProd(s0, s0);
    const corr = (q[0] - p - e + q[1]) / (2.0 * safe);
    return s0 > 0 ? s0 + corr : 0.0;
  }

  function ldexpOut(m, e) {
    return ldexp(m, Math.min(EXP_CLIP, Math.max(-EXP_CLIP, e)));
  }

  // (re, im) + i^k a
  function addPowerOfI(re, im, a, k) {
    const r = k % 4;
    if (r === 0) {
      return [ddAdd(re, a), im];
    }
    if (r === 1) {
      return [re, ddAdd(im, a)];
    }
    if (r === 2) {
      return [ddAdd(re, ddNeg(a)), im];
    }
    return [re, ddAdd(im, ddNeg(a))];
  }

  const ZERO = [0.0, 0.0];

  // T = sum_j (i x)^j n!/(n + j)!, so that r_n(i x) = (i x)^n/n! T (error.py's _tail_factor).
  function tailFactor(x, n) {
    let b = [1.0, 0.0];
    let re = [1.0, 0.0];
    let im = [0.0, 0.0];
    let active = x > 0;
    let j = 0;
    while (active) {
      j += 1;
      b = ddDivD(ddMulD(b, x), n + j);
      [re, im] = addPowerOfI(re, im, b, j);
      const rest = (b[0] * x) / (n + j + 1 - x);
      active = rest > TAIL_STOP * (Math.abs(re[0]) + Math.abs(im[0]));
    }
    return [re, im];
  }

  const R1_IS_X = 2 ** -26;

  // |r_M(i x)| for M = nmax, or for every M = 0..nmax (error.py's _remainder_moduli), x >= 0.
  function remainderModuli(x, nmax, every) {
    const [mx, ex] = frexp(x);
    let a = [1.0, 0.0];
    let bigE = 0;
    const sHalf = Math.sin(0.5 * x);
    let accRe = twoProd(2.0 * sHalf, sHalf);
    let accIm = [-Math.sin(x), 0.0];
    // |r_1(ix)| = 2 sin(x/2) is x to rounding below 2^-26 (error.py's _R1_IS_X): x/2 would
    // lose the last bit of a subnormal x.
    const r1 = x < R1_IS_X ? x : 2.0 * Math.abs(sHalf);
    const out = every ? new Array(nmax + 1).fill(NaN) : null;
    if (every) {
      out[0] = 1.0;
      if (nmax >= 1) {
        out[1] = r1;
      }
    }
    const store = [[a, bigE]];
    let headLast = 0.0;
    for (let k = 1; k <= nmax; k++) {
      a = ddDivD(ddMulD(a, mx), k);
      const d = frexp(a[0])[1];
      a = ddLdexp(a, -d);
      const shift = ex + d;
      bigE += shift;
      if (every) {
        store.push([a, bigE]);
      }
      // the head (S_k - e^{ix}) is kept only while it is the branch in use; past that the
      // library zeroes it and discards what follows, which is skipped here
      if (k < nmax && k + 1 < x) {
        accRe = ddLdexp(accRe, -shift);
        accIm = ddLdexp(accIm, -shift);
        [accRe, accIm] = addPowerOfI(accRe, accIm, a, k);
        const head = ldexpOut(ddAbsToFloat(accRe, accIm, null), bigE);
        if (every) {
          out[k + 1] = head;
        } else if (k + 1 === nmax) {
          headLast = head;
        }
      }
    }
    if (!every) {
      if (nmax === 0) {
        return 1.0;
      }
      if (nmax === 1) {
        return r1;
      }
      if (x <= nmax) {
        const [tailRe, tailIm] = tailFactor(x, nmax);
        return ldexpOut(ddAbsToFloat(tailRe, tailIm, a), bigE);
      }
      return headLast;
    }
    // the tails for nmax >= M >= max(x, 2), by the backward recurrence r_M = r_{M+1} + term
    if (nmax >= 2) {
      const [tailRe, tailIm] = tailFactor(Math.min(x, nmax), nmax);
      const [aN, eN] = store[nmax];
      let [rRe, rIm] = addPowerOfI(ZERO, ZERO, ddMul(tailRe, aN), nmax);
      [rRe, rIm] = addPowerOfI(rRe, rIm, ddMul(tailIm, aN), nmax + 1);
      let ePrev = eN;
      // below m = x the library zeroes the tail and keeps the head's values: stop there
      for (let m = nmax; m > 1 && m >= x; m--) {
        if (m < nmax) {
          const [aM, eM] = store[m];
          const shift = ePrev - eM;
          rRe = ddLdexp(rRe, shift);
          rIm = ddLdexp(rIm, shift);
          [rRe, rIm] = addPowerOfI(rRe, rIm, aM, m);
          ePrev = eM;
        }
        out[m] = ldexpOut(ddAbsToFloat(rRe, rIm, null), ePrev);
      }
    }
    return out;
  }

  function checkAngle(phi) {
    if (typeof phi !== "number" || !Number.isFinite(phi)) {
      throw new RangeError(`phi must be a finite number; got ${phi}`);
    }
    return Math.abs(phi);
  }

  function checkTerms(terms) {
    if (!Number.isInteger(terms) || terms < 0) {
      throw new RangeError(`terms must be an integer >= 0; got ${terms}`);
    }
    return terms;
  }

  // ||e^{phi [n]x} - S_N||_2 = |r_N(i phi)|, eq:truncation-error (error.truncation_error);
  // with every, the list for N = 0..terms (truncation_error(..., every=True)).
  function truncationError(phi, terms, every) {
    return remainderModuli(checkAngle(phi), checkTerms(terms), Boolean(every));
  }

  // |phi|^N/N! for N = 0..terms (lagrange_bound, eq:lagrange-bound): the library's loop for N
  // is the first N steps of the loop for terms, so every entry is lagrange_bound(phi, N).
  function lagrangeBounds(phi, terms) {
    const x = checkAngle(phi);
    const n = checkTerms(terms);
    const [mx, ex] = frexp(x);
    let a = [1.0, 0.0];
    let bigE = 0;
    const out = [ldexpOut(a[0] + a[1], bigE)];
    for (let k = 1; k <= n; k++) {
      a = ddDivD(ddMulD(a, mx), k);
      const d = frexp(a[0])[1];
      a = ddLdexp(a, -d);
      bigE += ex + d;
      out.push(ldexpOut(a[0] + a[1], bigE));
    }
    return out;
  }

  // log(k!) for the end of terms_needed's search, where the library calls math.lgamma (which
  // JavaScript lacks): a sum of logarithms, within 1e-13 of it for the angles used here, and
  // the search keeps a margin of 1e-6 in the logarithm, so it ends at the same N.
  function logFactorial(k) {
    let s = 0.0;
    for (let j = 2; j <= k; j++) {
      s += Math.log(j);
    }
    return s;
  }

  // N*(phi, tol) of eq:terms-needed in the spectral norm (error.terms_needed).
  function termsNeeded(phi, tol) {
    const x = checkAngle(phi);
    if (!(tol > 0) || !Number.isFinite(tol)) {
      throw new RangeError(`tol must be a finite number > 0; got ${tol}`);
    }
    if (x > TERMS_NEEDED_MAX_ANGLE) {
      throw new RangeError(`phi must have |phi| <= ${TERMS_NEEDED_MAX_ANGLE}; got ${x}`);
    }
    let n = Math.max(Math.ceil(x), 1);
    const logTol = Math.log(tol) - 1e-6;
    let logB = n * Math.log(x) - logFactorial(n);
    while (logB > logTol) {
      n += 1;
      logB = logB + Math.log(x) - Math.log(n);
    }
    const errs = remainderModuli(x, n, true);
    for (let m = n; m >= 0; m--) {
      if (errs[m] > tol) {
        return m + 1;
      }
    }
    return 0;
  }

  // The partial sums S_0..S_terms of Euler's series in float64, as [re, im] pairs
  // (series.euler_partial_sums). numpy forms term * (i phi) / k in complex128: the product
  // (tr 0 - ti phi, tr phi + ti 0), then the division by the real k as Smith's complex
  // division by k + 0i, which multiplies both parts by the rounded 1/k.
  function eulerPartialSums(phi, terms) {
    checkAngle(phi);
    const n = checkTerms(terms);
    let tr = 1.0;
    let ti = 0.0;
    let sr = 0.0;
    let si = 0.0;
    const out = [[0.0, 0.0]];
    for (let k = 0; k < n; k++) {
      if (k > 0) {
        const pr = tr * 0.0 - ti * phi;
        const pi = tr * phi + ti * 0.0;
        const rat = 0.0 / k;
        const scl = 1.0 / (k + 0.0 * rat);
        tr = (pr + pi * rat) * scl;
        ti = (pi - pr * rat) * scl;
      }
      sr = sr + tr;
      si = si + ti;
      out.push([sr, si]);
    }
    return out;
  }

  // --- rotate (closed_form.rotate, eq:rodrigues-vector in half angles) -----------------------

  function cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  }

  // |w| scaled by the power of two that brings max |w_i| into [1/2, 1) (_numeric.norm_scaled).
  function normScaled(w) {
    const m = Math.max(Math.abs(w[0]), Math.abs(w[1]), Math.abs(w[2]));
    const e = frexp(m)[1];
    const s = w.map((c) => ldexp(c, -e));
    const r = Math.sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    return ldexp(r, e);
  }

  // v' = v + 2 q0 (q x v) + 2 q x (q x v), q = sin(phi/2) n, q0 = cos(phi/2).
  function rotate(omega, v) {
    const phi = normScaled(omega);
    const h = 0.5 * phi;
    const c2 = 2.0 * Math.cos(h);
    const g = phi < TINY ? 0.5 : Math.sin(h) / phi;
    const q = omega.map((c) => g * c);
    const qxv = cross(q, v);
    const qxqxv = cross(q, qxv);
    return [0, 1, 2].map((i) => c2 * qxv[i] + v[i] + 2.0 * qxqxv[i]);
  }

  window.RodriguesNumerics = {
    frexp,
    ldexp,
    truncationError,
    lagrangeBounds,
    termsNeeded,
    eulerPartialSums,
    cross,
    rotate,
    EPS: 2 ** -52,
    // the double-double functions, for the test that holds them to rodrigues._double_double
    dd: {
      SPLIT,
      twoSum,
      quickTwoSum,
      split,
      twoProd,
      add: ddAdd,
      neg: ddNeg,
      mul: ddMul,
      mulD: ddMulD,
      divD: ddDivD,
      ldexp: ddLdexp,
      absToFloat: ddAbsToFloat,
    },
  };
})();
