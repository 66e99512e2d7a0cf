//! One Runge–Kutta step of either pair, its error estimate and its continuous extension.
//!
//! All work arrays live on the stack; nothing here allocates.

use crate::tableau::*;
use crate::{DenseStep, Method, QUADRATURES, Quadrature, System};

/// Stage derivatives `k_j`. DOPRI5 uses 0..7 (6 = FSAL stage `f(t + h, y_new)`); DOP853 uses
/// 0..12 for the step, 12 for `f(t + h, y_new)` and 13..16 for the dense output.
pub(crate) type Stages<const N: usize> = [[f64; N]; 16];

/// The quadrature integrands at the stages, indexed as [`Stages`] (ROS34PW2: stage `s` at
/// index `s`, 0..4, and `f(t + h, y_new)`'s at 5).
pub(crate) type QuadratureStages = [Quadrature; 16];

/// The stage arrays of a step: the derivatives, and the quadrature integrands when the system
/// gives them.
pub(crate) type StageArrays<'a, const N: usize> =
    (&'a mut Stages<N>, Option<&'a mut QuadratureStages>);

/// One evaluation into `$k[$ks]`, and the quadrature integrands into `$q[$qs]` when `$q`
/// (an `Option<&mut QuadratureStages>`) holds them.
macro_rules! evaluate {
    ($system:expr, $t:expr, $y:expr, $k:expr, $ks:expr, $q:expr, $qs:expr) => {
        match $q.as_deref_mut() {
            Some(q) => $system.rhs_quadrature($t, $y, &mut $k[$ks], &mut q[$qs]),
            None => $system.rhs($t, $y, &mut $k[$ks]),
        }
    };
}

/// `h Σ_j b[j] q_j`: the step's integral of the quadrature integrands by its weights `b`.
#[inline(always)]
fn integral(h: f64, b: &[f64], q: &QuadratureStages) -> Quadrature {
    let mut acc = [0.0; QUADRATURES];
    for (&bj, qj) in b.iter().zip(q) {
        if bj != 0.0 {
            for (a, &v) in acc.iter_mut().zip(qj) {
                *a += bj * v;
            }
        }
    }
    acc.map(|a| h * a)
}

/// Number of right-hand-side evaluations of one attempted step (stage 0 is given).
pub(crate) const fn attempt_evaluations(method: Method) -> u64 {
    match method {
        Method::Dp5 => 6,
        Method::Dop853 => 11,
        Method::Ros34pw2 => 3,
        Method::Ark436 => 5,
    }
}

/// Evaluations to complete an accepted step (the stage at its end, when not FSAL).
pub(crate) const fn finish_evaluations(method: Method) -> u64 {
    match method {
        Method::Dp5 => 0,
        Method::Dop853 => 1,
        Method::Ros34pw2 => 1,
        Method::Ark436 => 1,
    }
}

/// Evaluations to build a step's interpolant (DOP853's three dense-output stages).
pub(crate) const fn interpolant_evaluations(method: Method) -> u64 {
    match method {
        Method::Dp5 | Method::Ros34pw2 | Method::Ark436 => 0,
        Method::Dop853 => 3,
    }
}

/// The stages `first..last` of a tableau, unrolled so that each stage's coefficients are
/// constants (zero terms dropped at compile time); the same operations, in the same order, as
/// the loop `for s in first..last { k[s] = f(t + c[s] h, combine(y, h, a[s][..s], k)) }`.
macro_rules! stages {
    ($system:expr, $t:expr, $y:expr, $h:expr, ($k:expr, $q:expr), $a:ident, $c:ident, $cols:tt, [$($s:literal),*]) => {
        $(
            let ys = combine!($y, $h, $a[$s], $k, $cols);
            evaluate!($system, $t + $c[$s] * $h, &ys, $k, $s, $q, $s);
        )*
    };
}

/// `y + h · Σ_j a[j] k_j` over the listed columns, skipping zero coefficients. The columns are
/// literals, so each coefficient is a constant and a zero one (every column at or past the
/// stage's own in a row of an explicit tableau) drops out at compile time.
macro_rules! combine {
    ($y:expr, $h:expr, $a:expr, $k:expr, [$($j:literal),*]) => {{
        let mut acc = [0.0; N];
        $(
            let aj: f64 = $a[$j];
            if aj != 0.0 {
                for (s, &v) in acc.iter_mut().zip(&$k[$j]) {
                    *s += aj * v;
                }
            }
        )*
        let mut out = *$y;
        for (o, s) in out.iter_mut().zip(acc) {
            *o += $h * s;
        }
        out
    }};
}

/// `Σ_j e[j] k_j` over the listed columns (no step-size factor), unrolled as [`combine!`].
macro_rules! weighted {
    ($e:expr, $k:expr, [$($j:literal),*]) => {{
        let mut acc = [0.0; N];
        $(
            let ej: f64 = $e[$j];
            if ej != 0.0 {
                for (s, &v) in acc.iter_mut().zip(&$k[$j]) {
                    *s += ej * v;
                }
            }
        )*
        acc
    }};
}

/// `y + h · Σ_j a[j] k_j` and the two sums `Σ_j e[j] k_j`, `Σ_j f[j] k_j` in one pass over
/// the columns (each stage vector read once): the same operations in the same order as
/// [`combine!`] and two [`weighted!`], so bit for bit their results.
macro_rules! combine_and_weighted {
    ($y:expr, $h:expr, $a:expr, $e:expr, $f:expr, $k:expr, [$($j:literal),*]) => {{
        let (mut acc, mut ae, mut af) = ([0.0; N], [0.0; N], [0.0; N]);
        $(
            let (aj, ej, fj): (f64, f64, f64) = ($a[$j], $e[$j], $f[$j]);
            for i in 0..N {
                let v = $k[$j][i];
                if aj != 0.0 {
                    acc[i] += aj * v;
                }
                if ej != 0.0 {
                    ae[i] += ej * v;
                }
                if fj != 0.0 {
                    af[i] += fj * v;
                }
            }
        )*
        let mut out = *$y;
        for (o, s) in out.iter_mut().zip(acc) {
            *o += $h * s;
        }
        (out, ae, af)
    }};
}

/// The stages of ROS34PW2 (Hairer & Wanner, *Solving ODEs II*, §IV.7, eq. (7.4), in the
/// autonomised form: the time derivative of `f` is left out of the W-matrix as the non-stiff
/// rows of the Jacobian are, which a W-method allows):
///
/// ```text
/// (I − hγ J) K_i = h f(t + α_i h, y + Σ_{j<i} α_ij K_j) + h J Σ_{j<i} γ_ij K_j
/// y_new = y + Σ b_i K_i
/// ```
///
/// with `J` the system's stiff rows at `(t, y)`, 0 elsewhere: `(I − hγ J) x = b` is `x_i = b_i`
/// off the stiff rows, and on them the small system `(I − hγ J_SS) x_S = b_S + hγ J_SS̄ b_S̄`
/// (solved by its inverse, once a step). On entry `k[0] = f(t, y)`; on exit `k[1..=4]` hold
/// `K_1..K_4`, and `k[5]` is scratch. The quadrature integrands of stage `s` go to `q[s]`
/// (quadrature components have no stiff rows, so their `K_s` is `h q_s`).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // the stiff rows index several arrays at once
fn rosenbrock_stages<const N: usize, S: System<N> + ?Sized>(
    system: &S,
    t: f64,
    y: &[f64; N],
    h: f64,
    (k, mut q): StageArrays<'_, N>,
    y_new: &mut [f64; N],
) {
    let mut rows = crate::StiffRows::none();
    system.stiff_rows(t, y, &k[0], &mut rows);
    let m = rows.count.min(crate::StiffRows::<N>::MAX);
    let hg = h * ROS34PW2_GAMMA;
    // A = I − hγ J_SS and its inverse (Gauss–Jordan with partial pivoting; m ≤ 4).
    let mut a = [[0.0; 4]; 4];
    for r in 0..m {
        for c in 0..m {
            let delta = if r == c { 1.0 } else { 0.0 };
            a[r][c] = delta - hg * rows.row[r][rows.index[c]];
        }
    }
    let inv = invert(a, m);
    // Solves (I − hγ J) x = b in place.
    let solve = |b: &mut [f64; N]| {
        if m == 0 {
            return;
        }
        let mut c = [0.0; 4];
        for r in 0..m {
            let mut s = 0.0;
            for (j, &bj) in b.iter().enumerate() {
                if !rows.index[..m].contains(&j) {
                    s += rows.row[r][j] * bj;
                }
            }
            c[r] = b[rows.index[r]] + hg * s;
        }
        for r in 0..m {
            let mut x = 0.0;
            for q in 0..m {
                x += inv[r][q] * c[q];
            }
            b[rows.index[r]] = x;
        }
    };
    // J v (only the stiff rows).
    let jv = |v: &[f64; N]| {
        let mut out = [0.0; 4];
        for r in 0..m {
            out[r] = rows.row[r].iter().zip(v).map(|(a, b)| a * b).sum();
        }
        out
    };
    let mut b = [0.0; N];
    for i in 0..N {
        b[i] = h * k[0][i];
    }
    solve(&mut b);
    k[1] = b;
    for s in 1..4 {
        let mut ys = *y;
        let mut g = [0.0; N];
        for j in 0..s {
            let (al, ga) = (ROS34PW2_ALPHA[s][j], ROS34PW2_GAMMA_IJ[s][j]);
            for i in 0..N {
                ys[i] += al * k[1 + j][i];
                g[i] += ga * k[1 + j][i];
            }
        }
        evaluate!(system, t + ROS34PW2_C[s] * h, &ys, k, 5, q, s);
        let jg = jv(&g);
        let mut b = [0.0; N];
        for i in 0..N {
            b[i] = h * k[5][i];
        }
        for r in 0..m {
            b[rows.index[r]] += h * jg[r];
        }
        solve(&mut b);
        k[1 + s] = b;
    }
    *y_new = *y;
    for s in 0..4 {
        for i in 0..N {
            y_new[i] += ROS34PW2_B[s] * k[1 + s][i];
        }
    }
}

/// The stages of the additive Runge–Kutta pair ARK4(3)6L\[2\]SA (Kennedy & Carpenter 2003):
///
/// ```text
/// z_i = y + h Σ_{j<i} (a^E_ij f_E(Y_j) + a^I_ij f_I(Y_j)),   Y_i = z_i + hγ f_I(t + c_i h, Y_i)
/// y_new = y + h Σ b_j (f_E(Y_j) + f_I(Y_j))
/// ```
///
/// with the system solving each stage equation ([`System::imex_stage`]). On entry
/// `k[0] = f(t, y)` and `k[6] = f_I(t, y)`; on exit `k[j] = f(Y_j)` and `k[6 + j] = f_I(Y_j)`,
/// j = 0..6, so that `f_E(Y_j) = k[j] − k[6 + j]`. Stage `s`'s quadrature integrands go to
/// `q[s]`.
#[inline(always)]
fn ark_stages<const N: usize, S: System<N> + ?Sized>(
    system: &S,
    t: f64,
    y: &[f64; N],
    h: f64,
    (k, mut q): StageArrays<'_, N>,
    y_new: &mut [f64; N],
) {
    let hg = h * ARK436_GAMMA;
    for s in 1..6 {
        // z = y + h Σ_j (a^E k_j + (a^I − a^E) k_{6+j}).
        let mut acc = [0.0; N];
        for j in 0..s {
            let (ae, ai) = (ARK436_AE[s][j], ARK436_AI[s][j]);
            let d = ai - ae;
            for i in 0..N {
                acc[i] += ae * k[j][i] + d * k[6 + j][i];
            }
        }
        let mut z = *y;
        for (zi, a) in z.iter_mut().zip(acc) {
            *zi += h * a;
        }
        let (f, implicit) = k.split_at_mut(6);
        let mut ys = [0.0; N];
        let qs = q.as_deref_mut().map(|q| &mut q[s]);
        system.imex_stage(
            t + ARK436_C[s] * h,
            &z,
            hg,
            &mut ys,
            &mut f[s],
            &mut implicit[s],
            qs,
        );
    }
    let mut acc = [0.0; N];
    for j in 0..6 {
        let b = ARK436_B[j];
        if b != 0.0 {
            for (a, &v) in acc.iter_mut().zip(&k[j]) {
                *a += b * v;
            }
        }
    }
    *y_new = *y;
    for (o, a) in y_new.iter_mut().zip(acc) {
        *o += h * a;
    }
}

/// The inverse of the leading `m × m` block of `a` (Gauss–Jordan, partial pivoting); a singular
/// block gives non-finite entries, which the step's finiteness check rejects.
fn invert(mut a: [[f64; 4]; 4], m: usize) -> [[f64; 4]; 4] {
    let mut inv = [[0.0; 4]; 4];
    for (r, row) in inv.iter_mut().enumerate().take(m) {
        row[r] = 1.0;
    }
    for col in 0..m {
        let pivot = (col..m)
            .max_by(|&p, &q| a[p][col].abs().total_cmp(&a[q][col].abs()))
            .unwrap_or(col);
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let d = a[col][col];
        for c in 0..m {
            a[col][c] /= d;
            inv[col][c] /= d;
        }
        for r in 0..m {
            if r != col {
                let f = a[r][col];
                for c in 0..m {
                    a[r][c] -= f * a[col][c];
                    inv[r][c] -= f * inv[col][c];
                }
            }
        }
    }
    inv
}

#[inline(always)]
pub(crate) fn all_finite<const N: usize>(v: &[f64; N]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The interval of one step: from `(t, y)` over `h` to `t_new` (`t_new` is `t + h`, or exactly
/// the end time for the last step).
#[derive(Clone, Copy)]
pub(crate) struct Span<'a, const N: usize> {
    pub t: f64,
    pub y: &'a [f64; N],
    pub h: f64,
    pub t_new: f64,
}

/// Tolerance scale `atol + rtol · max(|y_i|, |y_new_i|)`.
#[inline(always)]
fn scale(y: f64, y_new: f64, rtol: f64, atol: f64) -> f64 {
    atol + rtol * y.abs().max(y_new.abs())
}

/// The root-mean-square of the local error estimate `h e` scaled component by component
/// (Hairer's norm of DOPRI5, ROS34PW2 and ARK4(3)6L; DOP853 combines two estimates).
#[inline(always)]
fn error_norm<const N: usize>(
    h: f64,
    e: &[f64; N],
    y: &[f64; N],
    y_new: &[f64; N],
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let r = h * e[i] / scale(y[i], y_new[i], rtol, atol);
        sum += r * r;
    }
    if N == 0 { 0.0 } else { (sum / N as f64).sqrt() }
}

/// Attempts the step `(t, y) → (t_new, y_new)` of length `h`, with `k[0] = f(t, y)` given.
///
/// Returns the scaled error norm (≤ 1 means acceptable; `+∞` if anything was not finite). For
/// DOPRI5 this also computes the FSAL stage `k[6] = f(t_new, y_new)`; for DOP853 the stages
/// 12..16 are left to [`finish`].
#[inline]
pub(crate) fn attempt<const N: usize, S: System<N> + ?Sized>(
    method: Method,
    system: &S,
    span: Span<'_, N>,
    (k, mut q): StageArrays<'_, N>,
    y_new: &mut [f64; N],
    (rtol, atol): (f64, f64),
) -> f64 {
    let Span { t, y, h, t_new } = span;
    let err = match method {
        Method::Ark436 => {
            ark_stages(system, t, y, h, (k, q), y_new);
            let mut e = [0.0; N];
            for j in 0..6 {
                let d = ARK436_B[j] - ARK436_B_HAT[j];
                for (ei, &v) in e.iter_mut().zip(&k[j]) {
                    *ei += d * v;
                }
            }
            error_norm(h, &e, y, y_new, rtol, atol)
        }
        Method::Ros34pw2 => {
            rosenbrock_stages(system, t, y, h, (k, q), y_new);
            // The stages K_s carry h already.
            let e: [f64; N] = std::array::from_fn(|i| {
                let mut e = 0.0;
                for s in 0..4 {
                    e += (ROS34PW2_B[s] - ROS34PW2_B_HAT[s]) * k[1 + s][i];
                }
                e
            });
            error_norm(1.0, &e, y, y_new, rtol, atol)
        }
        Method::Dp5 => {
            stages!(
                system,
                t,
                y,
                h,
                (k, q),
                DP5_A,
                DP5_C,
                [0, 1, 2, 3, 4, 5, 6],
                [1, 2, 3, 4, 5]
            );
            *y_new = combine!(y, h, DP5_A[6], k, [0, 1, 2, 3, 4, 5, 6]);
            evaluate!(system, t_new, y_new, k, 6, q, 6);
            let e = weighted!(DP5_E, k, [0, 1, 2, 3, 4, 5, 6]);
            error_norm(h, &e, y, y_new, rtol, atol)
        }
        Method::Dop853 => {
            stages!(
                system,
                t,
                y,
                h,
                (k, q),
                DOP853_A,
                DOP853_C,
                [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15],
                [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
            );
            let (sum, e5, e3) = combine_and_weighted!(
                y,
                h,
                DOP853_B,
                DOP853_E5,
                DOP853_E3,
                k,
                [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
            );
            *y_new = sum;
            let (mut s5, mut s3) = (0.0, 0.0);
            for i in 0..N {
                let sc = scale(y[i], y_new[i], rtol, atol);
                let (r5, r3) = (e5[i] / sc, e3[i] / sc);
                s5 += r5 * r5;
                s3 += r3 * r3;
            }
            // Hairer's DOP853 / SciPy: err = |h| · err5² / sqrt(N · (err5² + 0.01 · err3²)).
            let mut deno = s5 + 0.01 * s3;
            if deno <= 0.0 {
                deno = 1.0;
            }
            if N == 0 {
                0.0
            } else {
                h.abs() * s5 / (N as f64 * deno).sqrt()
            }
        }
    };
    if err.is_finite() && all_finite(y_new) {
        err
    } else {
        f64::INFINITY
    }
}

/// The step `(t, y) → (t_new, y_new)` of length `h` without its error estimate, with
/// `k[0] = f(t, y)` given: [`attempt`]'s stages and `y_new` (bit for bit), for fixed steps.
/// For DOPRI5 this also computes the FSAL stage `k[6] = f(t_new, y_new)`.
#[inline]
pub(crate) fn step<const N: usize, S: System<N> + ?Sized>(
    method: Method,
    system: &S,
    span: Span<'_, N>,
    (k, mut q): StageArrays<'_, N>,
    y_new: &mut [f64; N],
) {
    let Span { t, y, h, t_new } = span;
    match method {
        Method::Ros34pw2 => rosenbrock_stages(system, t, y, h, (k, q), y_new),
        Method::Ark436 => ark_stages(system, t, y, h, (k, q), y_new),
        Method::Dp5 => {
            stages!(
                system,
                t,
                y,
                h,
                (k, q),
                DP5_A,
                DP5_C,
                [0, 1, 2, 3, 4, 5, 6],
                [1, 2, 3, 4, 5]
            );
            *y_new = combine!(y, h, DP5_A[6], k, [0, 1, 2, 3, 4, 5, 6]);
            evaluate!(system, t_new, y_new, k, 6, q, 6);
        }
        Method::Dop853 => {
            stages!(
                system,
                t,
                y,
                h,
                (k, q),
                DOP853_A,
                DOP853_C,
                [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15],
                [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
            );
            *y_new = combine!(y, h, DOP853_B, k, [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]);
        }
    }
}

/// Completes an accepted step: DOP853's FSAL-like stage `k[12] = f(t_new, y_new)` (its three
/// dense-output stages are left to [`interpolant`]), ROS34PW2's `k[5] = f(t_new, y_new)`.
/// Returns `false` if it is not finite. No-op for DOPRI5.
#[inline]
pub(crate) fn finish<const N: usize, S: System<N> + ?Sized>(
    method: Method,
    system: &S,
    span: Span<'_, N>,
    (k, mut q): StageArrays<'_, N>,
    y_new: &[f64; N],
) -> bool {
    let Span { t_new, .. } = span;
    match method {
        Method::Dp5 => true,
        Method::Ros34pw2 => {
            evaluate!(system, t_new, y_new, k, 5, q, 5);
            all_finite(&k[5])
        }
        Method::Ark436 => {
            let (end, implicit) = k[12..].split_at_mut(1);
            let mut y_end = [0.0; N];
            let q_end = q.as_deref_mut().map(|q| &mut q[12]);
            system.imex_stage(
                t_new,
                y_new,
                0.0,
                &mut y_end,
                &mut end[0],
                &mut implicit[0],
                q_end,
            );
            all_finite(&k[12])
        }
        Method::Dop853 => {
            evaluate!(system, t_new, y_new, k, 12, q, 12);
            all_finite(&k[12])
        }
    }
}

/// Index of the stage holding `f(t_new, y_new)`, the next step's first stage.
#[inline(always)]
pub(crate) const fn fsal_index(method: Method) -> usize {
    match method {
        Method::Dp5 => 6,
        Method::Dop853 => 12,
        Method::Ros34pw2 => 5,
        Method::Ark436 => 12,
    }
}

/// The first stage of a step at `(t, y)`: `k[0] = f(t, y)` (and the quadrature integrands into
/// `q[0]`); for [`Method::Ark436`] also its stiff part `k[6] = f_I(t, y)`.
#[inline]
pub(crate) fn first<const N: usize, S: System<N> + ?Sized>(
    method: Method,
    system: &S,
    t: f64,
    y: &[f64; N],
    (k, mut q): StageArrays<'_, N>,
) {
    if method == Method::Ark436 {
        let (f, implicit) = k.split_at_mut(6);
        let mut y_same = [0.0; N];
        let q0 = q.as_deref_mut().map(|q| &mut q[0]);
        system.imex_stage(t, y, 0.0, &mut y_same, &mut f[0], &mut implicit[0], q0);
    } else {
        evaluate!(system, t, y, k, 0, q, 0);
    }
}

/// Moves the evaluation at the end of an accepted step into the first stage of the next one
/// (`k[0]`, `q[0]`; ARK4(3)6L\[2\]SA also its stiff part `k[6]`).
#[inline]
pub(crate) fn carry<const N: usize>(method: Method, (k, q): StageArrays<'_, N>) {
    let fsal = fsal_index(method);
    k[0] = k[fsal];
    if method == Method::Ark436 {
        k[6] = k[13];
    }
    if let Some(q) = q {
        q[0] = q[fsal];
    }
}

/// The step `(t, y) → (t_new, y_new)` whose stages `k` are complete (after [`attempt`] and
/// [`finish`]), with the quadrature's integrals over the step and its integrands at the end
/// when `q` holds them; its interpolant is built when first needed ([`interpolant`]). The
/// stages go into `spare` (an earlier step's block) when no clone shares it, else into a new
/// block.
#[inline]
pub(crate) fn dense<'s, const N: usize, S: System<N>>(
    system: &'s S,
    method: Method,
    span: Span<'_, N>,
    y_new: &[f64; N],
    k: &Stages<N>,
    q: Option<&QuadratureStages>,
    spare: Option<std::rc::Rc<[[f64; N]; 13]>>,
) -> DenseStep<'s, N> {
    let Span { t, y, h, t_new } = span;
    let quadrature = q.map_or([[0.0; QUADRATURES]; 2], |q| {
        let sum = match method {
            Method::Dp5 => integral(h, &DP5_A[6], q),
            Method::Dop853 => integral(h, &DOP853_B, q),
            Method::Ros34pw2 => integral(h, &ROS34PW2_B, q),
            Method::Ark436 => integral(h, &ARK436_B, q),
        };
        [sum, q[fsal_index(method)]]
    });
    let fresh = || std::rc::Rc::new(core::array::from_fn(|j| k[j]));
    let stages = match spare {
        Some(mut block) => match std::rc::Rc::get_mut(&mut block) {
            Some(unshared) => {
                unshared.copy_from_slice(&k[..13]);
                block
            }
            None => fresh(),
        },
        None => fresh(),
    };
    DenseStep {
        system,
        method,
        t_start: t,
        t_end: t_new,
        h,
        y_start: *y,
        y_end: *y_new,
        stages,
        coefficients: std::cell::OnceCell::new(),
        quadrature: quadrature[0],
        quadrature_end: quadrature[1],
    }
}

/// The continuous extension's coefficients `F₁..F₆` of a step from its stages `k_0..k_12`
/// (DOP853: with its three dense-output stages, evaluated here).
pub(crate) fn interpolant<const N: usize>(
    method: Method,
    system: &dyn System<N>,
    span: Span<'_, N>,
    y_new: &[f64; N],
    stages: &[[f64; N]; 13],
) -> [[f64; N]; 6] {
    let Span { t, y, h, .. } = span;
    let mut k: Stages<N> = [[0.0; N]; 16];
    k[..13].copy_from_slice(stages);
    if method == Method::Dop853 {
        let mut q: Option<&mut QuadratureStages> = None;
        stages!(
            system,
            t,
            y,
            h,
            (k, q),
            DOP853_A,
            DOP853_C,
            [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15],
            [13, 14, 15]
        );
    }
    let mut c = [[0.0; N]; 6];
    match method {
        // Cubic Hermite on f(t, y) = k[0] and f(t_new, y_new) (ROS34PW2: k[5]; ARK: k[12]), in
        // DOPRI5's nested form with its quartic term zero.
        Method::Ros34pw2 | Method::Ark436 => {
            let end = fsal_index(method);
            for i in 0..N {
                let dy = y_new[i] - y[i];
                let bspl = h * k[0][i] - dy;
                c[0][i] = bspl;
                c[1][i] = dy - h * k[end][i] - bspl;
            }
        }
        Method::Dp5 => {
            // contd5 of DOPRI5: y + θ(Δ + θ₁(b + θ(Δ − h f₁ − b + θ₁ h Σ dᵢkᵢ))), b = h f₀ − Δ.
            let d = weighted!(DP5_D, k, [0, 1, 2, 3, 4, 5, 6]);
            for i in 0..N {
                let dy = y_new[i] - y[i];
                let bspl = h * k[0][i] - dy;
                c[0][i] = bspl;
                c[1][i] = dy - h * k[6][i] - bspl;
                c[2][i] = h * d[i];
            }
        }
        Method::Dop853 => {
            // contd8 of DOP853 (SciPy's F vectors 1..7; F0 = Δ is recomputed from the ends).
            let d: [[f64; N]; 4] = [
                weighted!(
                    DOP853_D[0],
                    k,
                    [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
                ),
                weighted!(
                    DOP853_D[1],
                    k,
                    [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
                ),
                weighted!(
                    DOP853_D[2],
                    k,
                    [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
                ),
                weighted!(
                    DOP853_D[3],
                    k,
                    [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
                ),
            ];
            for i in 0..N {
                let dy = y_new[i] - y[i];
                c[0][i] = h * k[0][i] - dy;
                c[1][i] = 2.0 * dy - h * (k[12][i] + k[0][i]);
                for r in 0..4 {
                    c[2 + r][i] = h * d[r][i];
                }
            }
        }
    }
    c
}

/// Evaluates a continuous extension at `x = (t − t_start)/h`.
#[inline]
pub(crate) fn eval_dense<const N: usize>(
    method: Method,
    x: f64,
    y: &[f64; N],
    y_new: &[f64; N],
    c: &[[f64; N]; 6],
) -> [f64; N] {
    let x1 = 1.0 - x;
    let mut out = [0.0; N];
    match method {
        Method::Dp5 => {
            for i in 0..N {
                let dy = y_new[i] - y[i];
                out[i] = y[i] + x * (dy + x1 * (c[0][i] + x * (c[1][i] + x1 * c[2][i])));
            }
        }
        Method::Ros34pw2 | Method::Ark436 => {
            for i in 0..N {
                let dy = y_new[i] - y[i];
                out[i] = y[i] + x * (dy + x1 * (c[0][i] + x * c[1][i]));
            }
        }
        Method::Dop853 => {
            for i in 0..N {
                let dy = y_new[i] - y[i];
                let inner = c[3][i] + x1 * (c[4][i] + x * c[5][i]);
                out[i] =
                    y[i] + x * (dy + x1 * (c[0][i] + x * (c[1][i] + x1 * (c[2][i] + x * inner))));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The loop the unrolled macros stand for: `Σ_{j} a[j] k_j` over the nonzero coefficients,
    /// in column order.
    fn looped<const N: usize>(a: &[f64], k: &Stages<N>) -> [f64; N] {
        let mut acc = [0.0; N];
        for (&aj, kj) in a.iter().zip(k.iter()) {
            if aj != 0.0 {
                for (s, &v) in acc.iter_mut().zip(kj) {
                    *s += aj * v;
                }
            }
        }
        acc
    }

    /// A DOP853 step of a nonlinear system with the stages filled from a fixed sequence: the
    /// unrolled stage sums, error estimates and dense rows are the loop's, to the bit.
    #[test]
    fn unrolled_sums_are_the_loops_bit_for_bit() {
        const N: usize = 3;
        let mut k: Stages<N> = [[0.0; N]; 16];
        let mut x = 0.271_828_f64;
        for row in k.iter_mut() {
            for v in row.iter_mut() {
                x = (x * 3.7 + 0.123).fract(); // a fixed pseudo-random sequence in [0, 1)
                *v = 2.0 * x - 1.0;
            }
        }
        let (y, h) = ([1.5, -0.25, 3.0], 0.037);
        for s in 1..16 {
            let got = combine!(
                &y,
                h,
                DOP853_A[s],
                k,
                [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
            );
            let acc = looped(&DOP853_A[s][..s], &k);
            let want: [f64; N] = core::array::from_fn(|i| y[i] + h * acc[i]);
            assert_eq!(got, want, "stage {s}");
        }
        let cols12 = |e: &[f64; 12]| looped(e, &k);
        assert_eq!(
            weighted!(DOP853_E5, k, [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]),
            cols12(&DOP853_E5)
        );
        assert_eq!(
            weighted!(DOP853_E3, k, [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]),
            cols12(&DOP853_E3)
        );
        assert_eq!(
            weighted!(
                DOP853_D[2],
                k,
                [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
            ),
            looped(&DOP853_D[2], &k)
        );
        assert_eq!(
            weighted!(DP5_D, k, [0, 1, 2, 3, 4, 5, 6]),
            looped(&DP5_D, &k)
        );
        let (y_new, e5, e3) = combine_and_weighted!(
            &y,
            h,
            DOP853_B,
            DOP853_E5,
            DOP853_E3,
            k,
            [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
        );
        let b = cols12(&DOP853_B);
        let want: [f64; N] = core::array::from_fn(|i| y[i] + h * b[i]);
        assert_eq!(
            (y_new, e5, e3),
            (want, cols12(&DOP853_E5), cols12(&DOP853_E3))
        );
        // And the sums are not trivially zero.
        assert!(looped(&DOP853_E5, &k).iter().all(|v| v.abs() > 0.0));
    }
}
