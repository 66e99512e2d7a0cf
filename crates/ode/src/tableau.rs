//! Butcher tableaux of the two Dormand–Prince pairs, ROS34PW2 and ARK4(3)6L\[2\]SA.
//!
//! Both follow Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd ed.,
//! 1993), Sec. II.5 and II.6, and Hairer's Fortran codes `DOPRI5` and `DOP853`.

// The DOP853 values are printed with 17 significant digits (enough to round-trip every f64);
// some of them carry a digit more than the shortest representation.
#![allow(clippy::excessive_precision)]

// ---------------------------------------------------------------------------------------------
// DOPRI5: Dormand–Prince 5(4), 7 stages, FSAL (the last stage is f(t + h, y_new)).
// ---------------------------------------------------------------------------------------------

/// Nodes `c_i`.
pub(crate) const DP5_C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];

/// Runge–Kutta matrix; row 6 holds the 5th-order weights `b` (FSAL).
#[rustfmt::skip]
pub(crate) const DP5_A: [[f64; 7]; 7] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
];

/// Error weights `b - b̂` (the 7th stage is the FSAL stage).
pub(crate) const DP5_E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Shampine's continuous extension (`contd5` of DOPRI5): `rcont5 = h · Σ d_i k_i`.
pub(crate) const DP5_D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

// ---------------------------------------------------------------------------------------------
// DOP853: Dormand–Prince 8(5,3), 12 stages + FSAL stage + 3 dense-output stages.
// ---------------------------------------------------------------------------------------------

// DOP853 (Dormand–Prince 8(5,3)) coefficients, Hairer, Nørsett & Wanner, *Solving ODEs I*,
// code DOP853. Transcribed from SciPy 1.17.1's `integrate/_ivp/dop853_coefficients.py` and printed
// with 17 significant digits.

/// Nodes `c_i` of the 12 main stages, the FSAL stage (`c = 1`) and the 3 dense-output stages.
pub(crate) const DOP853_C: [f64; 16] = [
    0.0,
    5.2600151958767730e-2,
    7.8900227938151601e-2,
    1.1835034190722740e-1,
    2.8164965809277259e-1,
    3.3333333333333331e-1,
    2.5000000000000000e-1,
    3.0769230769230771e-1,
    6.5128205128205130e-1,
    5.9999999999999998e-1,
    8.5714285714285710e-1,
    1.0000000000000000e0,
    1.0000000000000000e0,
    1.0000000000000001e-1,
    2.0000000000000001e-1,
    7.7777777777777779e-1,
];

/// Runge–Kutta matrix, rows 0..16 (row 12 = the 8th-order weights `b`; rows 13..16 are the
/// extra dense-output stages, which also use the stage `f(t + h, y_new)` in column 12).
#[rustfmt::skip]
pub(crate) const DOP853_A: [[f64; 16]; 16] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [5.2600151958767730e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.9725056984537900e-2, 5.9175170953613701e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [2.9587585476806851e-2, 0.0, 8.8762756430420545e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [2.4136513415926669e-1, 0.0, -8.8454947932828609e-1, 9.2483400326179199e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.7037037037037035e-2, 0.0, 0.0, 1.7082860872947386e-1, 1.2546768756682242e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.7109375000000000e-2, 0.0, 0.0, 1.7025221101954405e-1, 6.0216538980455959e-2, -1.7578125000000000e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.7092000118504789e-2, 0.0, 0.0, 1.7038392571223998e-1, 1.0726203044637328e-1, -1.5319437748624402e-2, 8.2737891638140233e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [6.2411095871607569e-1, 0.0, 0.0, -3.3608926294469414e0, -8.6821934684172597e-1, 2.7592099699446710e1, 2.0154067550477894e1, -4.3489884181069961e1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [4.7766253643826434e-1, 0.0, 0.0, -2.4881146199716677e0, -5.9029082683684297e-1, 2.1230051448181193e1, 1.5279233632882423e1, -3.3288210968984863e1, -2.0331201708508627e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [-9.3714243008598730e-1, 0.0, 0.0, 5.1863724288440638e0, 1.0914373489967295e0, -8.1497870107469268e0, -1.8520065659996959e1, 2.2739487099350505e1, 2.4936055526796523e0, -3.0467644718982196e0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [2.2733101475165380e0, 0.0, 0.0, -1.0534495466737249e1, -2.0008720582248625e0, -1.7958931863118799e1, 2.7948884529419960e1, -2.8589982771350235e0, -8.8728569335306293e0, 1.2360567175794303e1, 6.4339274601576357e-1, 0.0, 0.0, 0.0, 0.0, 0.0],
    [5.4293734116568765e-2, 0.0, 0.0, 0.0, 0.0, 4.4503128927524092e0, 1.8915178993145003e0, -5.8012039600105849e0, 3.1116436695781990e-1, -1.5216094966251609e-1, 2.0136540080403034e-1, 4.4710615727772587e-2, 0.0, 0.0, 0.0, 0.0],
    [5.6167502283047954e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 2.5350021021662483e-1, -2.4623903747080250e-1, -1.2419142326381637e-1, 1.5329179827876568e-1, 8.2010522956346907e-3, 7.5678976605456994e-3, -8.2979999999999998e-3, 0.0, 0.0, 0.0],
    [3.1834648163502142e-2, 0.0, 0.0, 0.0, 0.0, 2.8300909672366776e-2, 5.3541988307438566e-2, -5.4923748571390991e-2, 0.0, 0.0, -1.0834732869724932e-4, 3.8257109083565839e-4, -3.4046500868740456e-4, 1.4131244367463250e-1, 0.0, 0.0],
    [-4.2889630158379194e-1, 0.0, 0.0, 0.0, 0.0, -4.6976214153611640e0, 7.6834211960625991e0, 4.0689898183971103e0, 3.5672718745528109e-1, 0.0, 0.0, 0.0, -1.3990241651590145e-3, 2.9475147891527724e0, -9.1509584721798696e0, 0.0],
];

/// 8th-order weights `b_i` (= row 12 of `DOP853_A`).
pub(crate) const DOP853_B: [f64; 12] = [
    5.4293734116568765e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.4503128927524092e0,
    1.8915178993145003e0,
    -5.8012039600105849e0,
    3.1116436695781990e-1,
    -1.5216094966251609e-1,
    2.0136540080403034e-1,
    4.4710615727772587e-2,
];

/// 5th-order error weights (`b - b̂₅`), 12 main stages (the FSAL stage has weight 0).
pub(crate) const DOP853_E5: [f64; 12] = [
    1.3120044994194880e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044e0,
    -4.9575894965725020e-1,
    1.6643771824549864e0,
    -3.5032884874997366e-1,
    3.3417911871301748e-1,
    8.1923206485115710e-2,
    -2.2355307863886294e-2,
];

/// 3rd-order error weights (`b - b̂₃`), 12 main stages.
pub(crate) const DOP853_E3: [f64; 12] = [
    -1.8980075407240762e-1,
    0.0,
    0.0,
    0.0,
    0.0,
    4.4503128927524092e0,
    1.8915178993145003e0,
    -5.8012039600105849e0,
    -4.2268232132379191e-1,
    -1.5216094966251609e-1,
    2.0136540080403034e-1,
    2.2651792198360821e-2,
];

/// Dense-output coefficients: `F[3 + r] = h · Σ_j D[r][j] k_j` over all 16 stages.
#[rustfmt::skip]
pub(crate) const DOP853_D: [[f64; 16]; 4] = [
    [-8.4289382761090135e0, 0.0, 0.0, 0.0, 0.0, 5.6671495351937773e-1, -3.0689499459498917e0, 2.3846676565120699e0, 2.1170345824450281e0, -8.7139158377797299e-1, 2.2404374302607883e0, 6.3157877876946877e-1, -8.8990336451333307e-2, 1.8148505520854727e1, -9.1946323924783560e0, -4.4360363875948936e0],
    [1.0427508642579134e1, 0.0, 0.0, 0.0, 0.0, 2.4228349177525817e2, 1.6520045171727028e2, -3.7454675472269020e2, -2.2113666853125306e1, 7.7334326684722638e0, -3.0674084731089398e1, -9.3321305264302286e0, 1.5697238121770845e1, -3.1139403219565178e1, -9.3529243588444793e0, 3.5816841486394082e1],
    [1.9985053242002433e1, 0.0, 0.0, 0.0, 0.0, -3.8703730874935178e2, -1.8917813819516758e2, 5.2780815920542364e2, -1.1573902539959629e1, 6.8812326946963003e0, -1.0006050966910838e0, 7.7771377980534429e-1, -2.7782057523535082e0, -6.0196695231264123e1, 8.4320405506677162e1, 1.1992291136182789e1],
    [-2.5693933462703750e1, 0.0, 0.0, 0.0, 0.0, -1.5418974869023643e2, -2.3152937917604550e2, 3.5763911791061412e2, 9.3405324183624316e1, -3.7458323136451632e1, 1.0409964950896230e2, 2.9840293426660502e1, -4.3533456590011141e1, 9.6324553959188279e1, -3.9177261675615441e1, -1.4972683625798564e2],
];

// ROS34PW2: J. Rang and L. Angermann, "New Rosenbrock W-methods of order 3 for partial
// differential algebraic equations of index 1", BIT Numer. Math. 45 (2005) 761–787, Table 3.2
// (the coefficients as in KPP/MATLODE's `Ros34PW2`). γ is the diagonal of the stage matrix;
// α_ij and γ_ij (j < i) its lower parts; b the weights (b = the last row of α + γ: stiffly
// accurate), b̂ the embedded order-2 weights.
pub(crate) const ROS34PW2_GAMMA: f64 = 4.358_665_215_084_590e-1;
pub(crate) const ROS34PW2_ALPHA: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [8.717_330_430_169_180_1e-1, 0.0, 0.0],
    [8.445_706_001_536_942_3e-1, -1.129_906_423_648_418_5e-1, 0.0],
    [0.0, 0.0, 1.0],
];
pub(crate) const ROS34PW2_GAMMA_IJ: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [-8.717_330_430_169_180_1e-1, 0.0, 0.0],
    [-9.033_805_701_304_408_2e-1, 5.418_067_238_809_532_6e-2, 0.0],
    [
        2.421_238_070_609_534_6e-1,
        -1.223_250_583_904_514_7,
        5.452_602_553_351_021_4e-1,
    ],
];
/// Stage times α_i = Σ_j α_ij.
pub(crate) const ROS34PW2_C: [f64; 4] = [
    0.0,
    8.717_330_430_169_180_1e-1,
    8.445_706_001_536_942_3e-1 - 1.129_906_423_648_418_5e-1,
    1.0,
];
pub(crate) const ROS34PW2_B: [f64; 4] = [
    2.421_238_070_609_534_6e-1,
    -1.223_250_583_904_514_7,
    1.545_260_255_335_102_0,
    4.358_665_215_084_590e-1,
];
pub(crate) const ROS34PW2_B_HAT: [f64; 4] = [
    3.781_090_314_581_936_9e-1,
    -9.604_229_221_242_317_8e-2,
    0.5,
    2.179_332_607_542_295e-1,
];

// ARK4(3)6L[2]SA: C. A. Kennedy and M. H. Carpenter, "Additive Runge–Kutta schemes for
// convection–diffusion–reaction equations", Appl. Numer. Math. 44 (2003) 139–181 (also
// NASA/TM-2001-211038): an explicit tableau (ERK) and an L-stable, stiffly
// accurate ESDIRK with γ = 1/4 and stage order 2, sharing the nodes c, the order-4 weights b
// (= the ESDIRK's last row) and the embedded order-3 weights b̂. The rationals as the paper
// prints them (SUNDIALS ARKODE ships the same numbers as `ARK436L2SA_ERK_6_3_4` and
// `ARK436L2SA_DIRK_6_3_4`).

/// The ESDIRK's diagonal γ.
pub(crate) const ARK436_GAMMA: f64 = 0.25;

/// Nodes `c_i`.
pub(crate) const ARK436_C: [f64; 6] = [0.0, 0.5, 83.0 / 250.0, 31.0 / 50.0, 17.0 / 20.0, 1.0];

/// The explicit tableau `a^E_ij` (strictly lower).
#[rustfmt::skip]
pub(crate) const ARK436_AE: [[f64; 6]; 6] = [
    [0.0; 6],
    [0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
    [13861.0 / 62500.0, 6889.0 / 62500.0, 0.0, 0.0, 0.0, 0.0],
    [
        -116923316275.0 / 2393684061468.0,
        -2731218467317.0 / 15368042101831.0,
        9408046702089.0 / 11113171139209.0,
        0.0, 0.0, 0.0,
    ],
    [
        -451086348788.0 / 2902428689909.0,
        -2682348792572.0 / 7519795681897.0,
        12662868775082.0 / 11960479115383.0,
        3355817975965.0 / 11060851509271.0,
        0.0, 0.0,
    ],
    [
        647845179188.0 / 3216320057751.0,
        73281519250.0 / 8382639484533.0,
        552539513391.0 / 3454668386233.0,
        3354512671639.0 / 8306763924573.0,
        4040.0 / 17871.0,
        0.0,
    ],
];

/// The implicit (ESDIRK) tableau `a^I_ij`, the diagonal γ included (`a^I_00 = 0`: the first
/// stage is explicit).
#[rustfmt::skip]
pub(crate) const ARK436_AI: [[f64; 6]; 6] = [
    [0.0; 6],
    [0.25, 0.25, 0.0, 0.0, 0.0, 0.0],
    [8611.0 / 62500.0, -1743.0 / 31250.0, 0.25, 0.0, 0.0, 0.0],
    [5012029.0 / 34652500.0, -654441.0 / 2922500.0, 174375.0 / 388108.0, 0.25, 0.0, 0.0],
    [
        15267082809.0 / 155376265600.0,
        -71443401.0 / 120774400.0,
        730878875.0 / 902184768.0,
        2285395.0 / 8070912.0,
        0.25,
        0.0,
    ],
    [82889.0 / 524892.0, 0.0, 15625.0 / 83664.0, 69875.0 / 102672.0, -2260.0 / 8211.0, 0.25],
];

/// Order-4 weights `b` (both parts; the ESDIRK's last row: stiffly accurate).
pub(crate) const ARK436_B: [f64; 6] = [
    82889.0 / 524892.0,
    0.0,
    15625.0 / 83664.0,
    69875.0 / 102672.0,
    -2260.0 / 8211.0,
    0.25,
];

/// Embedded order-3 weights `b̂` (both parts).
pub(crate) const ARK436_B_HAT: [f64; 6] = [
    4586570599.0 / 29645900160.0,
    0.0,
    178811875.0 / 945068544.0,
    814220225.0 / 1159782912.0,
    -3700637.0 / 11593932.0,
    61727.0 / 225920.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// `Σ_j a_ij v_j` for each stage i.
    fn times(a: &[[f64; 6]; 6], v: &[f64; 6]) -> [f64; 6] {
        core::array::from_fn(|i| (0..6).map(|j| a[i][j] * v[j]).sum())
    }

    fn dot(b: &[f64; 6], v: &[f64; 6]) -> f64 {
        b.iter().zip(v).map(|(x, y)| x * y).sum()
    }

    /// The order conditions of the additive pair ARK4(3)6L\[2\]SA (Kennedy & Carpenter 2003,
    /// Sec. 2.1, with shared b and c): every tree to order 4 in each colouring — the explicit
    /// and implicit tableaux alone and the coupling trees `b a^E a^I c`, `b a^I a^E c` — and the
    /// embedded weights to order 3; the row sums of both tableaux are the nodes. To 1e-14.
    #[test]
    fn ark436_satisfies_its_order_conditions() {
        let (c, b, bh) = (&ARK436_C, &ARK436_B, &ARK436_B_HAT);
        let tol = 1e-14;
        let check = |name: &str, got: f64, want: f64| {
            assert!((got - want).abs() < tol, "{name}: {got} vs {want}");
        };
        let ones = [1.0; 6];
        let c2: [f64; 6] = core::array::from_fn(|i| c[i] * c[i]);
        let c3: [f64; 6] = core::array::from_fn(|i| c[i] * c[i] * c[i]);
        let tableaux = [("E", &ARK436_AE), ("I", &ARK436_AI)];
        for (name, a) in tableaux {
            let rows = times(a, &ones);
            for i in 0..6 {
                check(&format!("row sum {name}{i}"), rows[i], c[i]);
            }
        }
        assert!(
            ARK436_AE
                .iter()
                .enumerate()
                .all(|(i, r)| r[i..].iter().all(|&x| x == 0.0))
        );
        for (i, row) in ARK436_AI.iter().enumerate().skip(1) {
            assert_eq!(row[i], ARK436_GAMMA);
        }
        assert_eq!(ARK436_AI[5], *b, "stiffly accurate");
        for (w, order, name) in [(b, 4, "b"), (bh, 3, "b̂")] {
            check(&format!("{name} 1"), dot(w, &ones), 1.0);
            check(&format!("{name} c"), dot(w, c), 0.5);
            check(&format!("{name} c²"), dot(w, &c2), 1.0 / 3.0);
            for (x, a) in tableaux {
                check(&format!("{name} a{x}c"), dot(w, &times(a, c)), 1.0 / 6.0);
            }
            if order < 4 {
                continue;
            }
            check(&format!("{name} c³"), dot(w, &c3), 0.25);
            for (x, a) in tableaux {
                let ac = times(a, c);
                let cac: [f64; 6] = core::array::from_fn(|i| c[i] * ac[i]);
                check(&format!("{name} c a{x}c"), dot(w, &cac), 1.0 / 8.0);
                check(
                    &format!("{name} a{x}c²"),
                    dot(w, &times(a, &c2)),
                    1.0 / 12.0,
                );
                for (y, a2) in tableaux {
                    let aac = times(a, &times(a2, c));
                    check(&format!("{name} a{x}a{y}c"), dot(w, &aac), 1.0 / 24.0);
                }
            }
        }
        // The embedded weights are not of order 4 (else the estimate would be no estimate).
        assert!((dot(bh, &c3) - 0.25).abs() > 1e-4);
    }

    /// The ESDIRK is L-stable: its stability function R(z) = 1 + z bᵀ (I − zA)⁻¹ 1 vanishes
    /// at −∞ (stiffly accurate, invertible stages) and stays within the unit disc on the
    /// negative axis.
    #[test]
    fn ark436_implicit_part_is_l_stable() {
        let r = |z: f64| {
            // Forward substitution of (I − zA) u = 1 (lower triangular).
            let mut u = [0.0; 6];
            for i in 0..6 {
                let s: f64 = (0..i).map(|j| ARK436_AI[i][j] * u[j]).sum();
                u[i] = (1.0 + z * s) / (1.0 - z * ARK436_AI[i][i]);
            }
            1.0 + z * dot(&ARK436_B, &u)
        };
        assert!(r(-1e12).abs() < 1e-9, "R(-1e12) = {}", r(-1e12));
        for k in 0..200 {
            let z = -(10f64).powf(-3.0 + 0.05 * k as f64);
            assert!(r(z).abs() <= 1.0, "R({z}) = {}", r(z));
        }
    }
}
