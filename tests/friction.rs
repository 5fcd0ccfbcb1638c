//! Friction: the mollifiers and the μ blend, tangent bases, closest points and relative
//! velocities equal IPC Toolkit 1.6.1's; friction collisions and the friction potential on the
//! tutorial bunny equal ipctk's; finite differences of the assembled derivatives; bad input.

use diffipc::friction::*;

/// ipctk 1.6.1 at (y, eps_v, mu_s, mu_k): smooth_friction_f0, _f1, _f2, _f1_over_x,
/// _f2_x_minus_f1_over_x3, smooth_mu, smooth_mu_derivative, smooth_mu_f0, _f1, _f2,
/// _f1_over_x, _f2_x_minus_mu_f1_over_x3 (printed by a throwaway script with repr()).
const MOLLIFIERS: [[f64; 16]; 42] = [
    [
        0.0,
        0.001,
        0.2858013800881416,
        0.053930702381656426,
        0.0003333333333333333,
        0.0,
        2000.0,
        2000.0,
        f64::NEG_INFINITY,
        0.2858013800881416,
        -0.0,
        -3.516012951385071e-05,
        0.0,
        571.6027601762833,
        571.6027601762833,
        f64::NEG_INFINITY,
    ],
    [
        1e-09,
        0.001,
        0.38336888078551823,
        0.40847320541999865,
        0.00033333333333433334,
        1.999999e-06,
        1999.9979999999998,
        1999.999,
        -999999999999999.8,
        0.3833688807855684,
        0.00010041729853792169,
        0.0001419108095357847,
        7.667373782022561e-07,
        766.7369948335761,
        766.7373782022561,
        -383368679951071.8,
    ],
    [
        0.0001,
        0.001,
        0.045275193902445166,
        0.04875771072716806,
        0.000343,
        0.19,
        1800.0,
        1899.9999999999998,
        -9999999999.999998,
        0.04534484423893962,
        1.3930067298891569,
        1.7488641544060493e-05,
        0.008615520405398529,
        81.88539090877026,
        86.15520405398527,
        -426981314.52150226,
    ],
    [
        0.0003,
        0.001,
        0.9991761150650714,
        0.6523691115879877,
        0.0004143333333333333,
        0.51,
        1399.9999999999998,
        1700.0,
        -3333333333.3333335,
        0.9367508544391964,
        -416.16840417250046,
        0.00021644099056531706,
        0.47774293576399013,
        1099.2053100868995,
        1592.476452546634,
        -5480790471.774824,
    ],
    [
        0.0004999999,
        0.001,
        0.23451020166982395,
        0.43494755222514203,
        0.0005416665916666717,
        0.74999989999999,
        1000.0002000000001,
        1500.0001,
        -2000000400.00008,
        0.33472883686001687,
        400.87462093569593,
        0.0002497942113482911,
        0.2510465941721256,
        635.3848294200901,
        502.09328876290897,
        533166375.8952535,
    ],
    [
        0.0005,
        0.001,
        0.9741861932592554,
        0.8976776081085488,
        0.0005416666666666666,
        0.75,
        1000.0,
        1500.0,
        -1999999999.9999998,
        0.9359319006839021,
        -153.01717030141316,
        0.0004808226796106221,
        0.7019489255129265,
        821.1690229578422,
        1403.897851025853,
        -2330915312.2720456,
    ],
    [
        0.0007,
        0.001,
        0.844231037608741,
        0.39240466433477816,
        0.000709,
        0.9099999999999999,
        600.0000000000001,
        1300.0,
        -1428571428.5714285,
        0.4737334115240915,
        -542.1916479287554,
        0.0002705212075292485,
        0.43109740448692324,
        -209.15435270071245,
        615.853434981319,
        -1683689362.6163902,
    ],
    [
        0.00099,
        0.001,
        0.4930230187317426,
        0.676689351831066,
        0.0009900003333333332,
        0.9999,
        20.000000000000018,
        1010.0,
        -1010101010.10101,
        0.6766526185644461,
        7.346653323972944,
        0.0006699228063127479,
        0.6765849533025897,
        20.87897102992948,
        683.4191447500906,
        -675992422.9365987,
    ],
    [
        0.001,
        0.001,
        0.06080271295805606,
        0.5555961169207234,
        0.001,
        1.0,
        0.0,
        1000.0,
        -999999999.9999999,
        0.5555961169207234,
        0.0,
        0.0005555961169207234,
        0.5555961169207234,
        0.0,
        555.5961169207234,
        -555596116.9207233,
    ],
    [
        0.0015,
        0.001,
        0.27145160453010153,
        0.8796511733349222,
        0.0015,
        1.0,
        0.0,
        666.6666666666666,
        -296296296.2962963,
        0.8796511733349222,
        0.0,
        0.0013194767600023833,
        0.8796511733349222,
        0.0,
        586.4341155566148,
        -260637384.6918288,
    ],
    [
        0.01,
        0.001,
        0.06421443731219101,
        0.679181533021365,
        0.01,
        1.0,
        0.0,
        100.0,
        -999999.9999999999,
        0.679181533021365,
        0.0,
        0.0067918153302136495,
        0.679181533021365,
        0.0,
        67.9181533021365,
        -679181.533021365,
    ],
    [
        0.0010465038008689942,
        0.001,
        0.8700885023275033,
        0.2273185251609081,
        0.0010465038008689942,
        1.0,
        0.0,
        955.5627023710965,
        -872524378.2244595,
        0.2273185251609081,
        0.0,
        0.00023788970058882445,
        0.2273185251609081,
        0.0,
        217.21710420176944,
        -198340954.8249225,
    ],
    [
        0.001050323026657442,
        0.001,
        0.895448239414126,
        0.872195468024335,
        0.001050323026657442,
        1.0,
        0.0,
        952.0880477907921,
        -863040824.3365335,
        0.872195468024335,
        0.0,
        0.0009160869838122237,
        0.872195468024335,
        0.0,
        830.4068804432653,
        -752740295.7063107,
    ],
    [
        0.0006699232293547846,
        0.001,
        0.01851721767021075,
        0.7074955673371773,
        0.0006819105916231309,
        0.8910493254804258,
        660.1535412904307,
        1330.0767706452152,
        -1492708352.5124488,
        0.5573662554859793,
        909.6629948101692,
        0.0004978869943696931,
        0.4966408259963325,
        1178.5019052949615,
        741.3399091634074,
        974074840.8665794,
    ],
    [
        0.0,
        0.1,
        0.2032528361145648,
        0.32494264457560607,
        0.03333333333333333,
        0.0,
        20.0,
        20.0,
        f64::NEG_INFINITY,
        0.2032528361145648,
        0.0,
        0.013620146263085732,
        0.0,
        4.065056722291295,
        4.065056722291295,
        f64::NEG_INFINITY,
    ],
    [
        1e-07,
        0.1,
        0.8062153310270436,
        0.31645208740449016,
        0.033333333333433336,
        1.999999e-06,
        19.999979999999997,
        19.99999,
        -999999999.9999999,
        0.806215331026064,
        -1.9590529744902133e-05,
        -0.0006753380861198889,
        1.6124298558367972e-06,
        16.12429049617548,
        16.124298558367972,
        -806219249.130054,
    ],
    [
        0.010000000000000002,
        0.1,
        0.1490385835335558,
        0.6985119903183108,
        0.0343,
        0.19000000000000003,
        18.0,
        18.999999999999996,
        -9999.999999999996,
        0.1600280516692509,
        2.1978936271390204,
        0.036025177491548564,
        0.030405329817157677,
        3.2981047192029305,
        3.0405329817157667,
        2575.717374871629,
    ],
    [
        0.03,
        0.1,
        0.4485441007603762,
        0.798939490963134,
        0.041433333333333336,
        0.51,
        13.999999999999998,
        17.0,
        -3333.333333333333,
        0.5116152709968727,
        4.204744682433093,
        0.03854417977454657,
        0.26092378820840506,
        9.307033581997093,
        8.697459606946834,
        677.304416722511,
    ],
    [
        0.04999999,
        0.1,
        0.23551645730617143,
        0.3197846543182863,
        0.05416665916666717,
        0.7499998999999901,
        10.000002,
        15.000001,
        -2000.0004000000797,
        0.27765053895859115,
        1.685363603169509,
        0.01791856642203069,
        0.20823787645388672,
        4.040528478727744,
        4.164758362029406,
        -49.69197319745212,
    ],
    [
        0.05,
        0.1,
        0.7998795260549534,
        0.5070681389233913,
        0.05416666666666667,
        0.75,
        10.0,
        15.0,
        -1999.9999999999995,
        0.6534738324891723,
        -5.8562277426312415,
        0.025392110199501796,
        0.4901053743668793,
        2.142567517918292,
        9.802107487337585,
        -3063.815987767716,
    ],
    [
        0.06999999999999999,
        0.1,
        0.506385001421571,
        0.2361941283958635,
        0.07089999999999999,
        0.91,
        6.000000000000003,
        13.000000000000002,
        -1428.5714285714287,
        0.28482848554049084,
        -3.2422904763084905,
        0.016286082684678543,
        0.2591939218418467,
        -1.2415134201977807,
        3.7027703120263813,
        -1009.0374963722787,
    ],
    [
        0.099,
        0.1,
        0.01453628036381327,
        0.9332239002254337,
        0.09900003333333335,
        0.9999,
        0.20000000000000018,
        10.1,
        -1010.1010101010099,
        0.9330401627014614,
        0.36747504794464847,
        0.09238925847194782,
        0.9329468586851912,
        0.5540463329801465,
        9.42370564328476,
        -904.9749321808607,
    ],
    [
        0.1,
        0.1,
        0.08582579108682997,
        0.84492680147361,
        0.1,
        1.0,
        0.0,
        10.0,
        -999.9999999999998,
        0.84492680147361,
        0.0,
        0.084492680147361,
        0.84492680147361,
        0.0,
        8.4492680147361,
        -844.9268014736098,
    ],
    [
        0.15000000000000002,
        0.1,
        0.36788073891151674,
        0.9510229811957994,
        0.15000000000000002,
        1.0,
        0.0,
        6.666666666666666,
        -296.2962962962962,
        0.9510229811957994,
        0.0,
        0.14265344717936992,
        0.9510229811957994,
        0.0,
        6.340153207971996,
        -281.7845870209775,
    ],
    [
        1.0,
        0.1,
        0.3994252615788064,
        0.9364420618420031,
        1.0,
        1.0,
        0.0,
        1.0,
        -1.0,
        0.9364420618420031,
        0.0,
        0.9364420618420031,
        0.9364420618420031,
        0.0,
        0.9364420618420031,
        -0.9364420618420031,
    ],
    [
        0.00015595886628772427,
        0.1,
        0.5561597755338971,
        0.24013532830277584,
        0.033333576438565944,
        0.00311674500895711,
        19.968808226742453,
        19.984404113371227,
        -641194.7097352754,
        0.5561582381907543,
        -0.019714725803748164,
        0.0007624192328774198,
        0.001733403413071413,
        11.105755756380871,
        11.114490982984604,
        -359131.94420887146,
    ],
    [
        0.06543731552197639,
        0.1,
        0.7414216700278128,
        0.6743897148867628,
        0.06681357760641951,
        0.8805420841672585,
        6.912536895604724,
        13.456268447802362,
        -1528.1800483764669,
        0.6904047101974501,
        -0.9267217261940575,
        0.04488710697444157,
        0.6079304024361548,
        3.9564305519131655,
        9.290271118044082,
        -1245.6300612828252,
    ],
    [
        0.05676671678283486,
        0.1,
        0.6842052123845983,
        0.46382436008336725,
        0.05946031861676149,
        0.8130883222264387,
        8.646656643433028,
        14.323328321716513,
        -1761.5956262286077,
        0.5462078697889483,
        -3.8111151212717447,
        0.02652505272062766,
        0.44411524043357303,
        1.6240987062393588,
        7.823514650892489,
        -1923.8146280418853,
    ],
    [
        0.0,
        2.0,
        0.6922222746448299,
        0.6353867998907108,
        0.6666666666666666,
        0.0,
        1.0,
        1.0,
        f64::NEG_INFINITY,
        0.6922222746448299,
        -0.0,
        0.39754160733150257,
        0.0,
        0.6922222746448299,
        0.6922222746448299,
        f64::NEG_INFINITY,
    ],
    [
        2e-06,
        2.0,
        0.3765125255876922,
        0.7985233458061055,
        0.6666666666686666,
        1.999999e-06,
        0.999999,
        0.9999995,
        -125000.0,
        0.37651252558853626,
        8.440216404368266e-07,
        0.7257705231382628,
        7.53024674664547e-07,
        0.3765121490776987,
        0.37651233733227346,
        -47063.64368795782,
    ],
    [
        0.2,
        2.0,
        0.19402547600704456,
        0.3904589137977216,
        0.6859999999999999,
        0.19,
        0.9,
        0.95,
        -1.25,
        0.1979541447628581,
        0.03928668755813541,
        0.3541268092754001,
        0.03761128750494304,
        0.18562320092261803,
        0.18805643752471518,
        -0.060830915052429456,
    ],
    [
        0.6,
        2.0,
        0.797933886097021,
        0.3804753706433236,
        0.8286666666666667,
        0.51,
        0.7,
        0.85,
        -0.4166666666666667,
        0.7227913533153555,
        -0.25047510927221844,
        0.18562909513068065,
        0.3686235901908313,
        0.37821164159191745,
        0.6143726503180521,
        -0.6560028020170409,
    ],
    [
        0.9999998,
        2.0,
        0.7132578641244521,
        0.6125178041653119,
        1.0833331833333433,
        0.7499998999999901,
        0.5000001000000001,
        0.75000005,
        -0.25000005000001,
        0.662887854292892,
        -0.10074003981112827,
        0.6492893465850396,
        0.497165824430877,
        0.25588897365089025,
        0.4971659238640617,
        -0.2412770467239805,
    ],
    [
        1.0,
        2.0,
        0.9410009752426018,
        0.9916767169901963,
        1.0833333333333333,
        0.75,
        0.5,
        0.75,
        -0.25,
        0.9663388461163991,
        0.05067574174759448,
        1.0814955068202885,
        0.7247541345872993,
        0.5211762293688954,
        0.7247541345872993,
        -0.20357790521840402,
    ],
    [
        1.4,
        2.0,
        0.7236762546507963,
        0.8088438090346699,
        1.418,
        0.9099999999999999,
        0.30000000000000004,
        0.65,
        -0.17857142857142858,
        0.7935136492455727,
        0.05110053263032415,
        1.149840987443259,
        0.7220974208134711,
        0.28455557946726684,
        0.5157838720096223,
        -0.11797361864405888,
    ],
    [
        1.98,
        2.0,
        0.15286502314567285,
        0.7128902625665684,
        1.9800006666666663,
        0.9999,
        0.010000000000000009,
        0.505,
        -0.12626262626262627,
        0.7127782575186842,
        0.011200504788417921,
        1.4115239417974976,
        0.7127069796929323,
        0.018327167313125926,
        0.3599530200469355,
        -0.08714056033410107,
    ],
    [
        2.0,
        2.0,
        0.8476243802545339,
        0.40122574799263144,
        2.0,
        1.0,
        0.0,
        0.5,
        -0.125,
        0.40122574799263144,
        0.0,
        0.8024514959852629,
        0.40122574799263144,
        0.0,
        0.20061287399631572,
        -0.05015321849907893,
    ],
    [
        3.0,
        2.0,
        0.5532500397935409,
        0.4794877517608621,
        3.0,
        1.0,
        0.0,
        0.3333333333333333,
        -0.037037037037037035,
        0.4794877517608621,
        0.0,
        1.4384632552825862,
        0.4794877517608621,
        0.0,
        0.15982925058695402,
        -0.01775880562077267,
    ],
    [
        20.0,
        2.0,
        0.9585229997993715,
        0.3172778402767157,
        20.0,
        1.0,
        0.0,
        0.05,
        -0.000125,
        0.3172778402767157,
        0.0,
        6.345556805534313,
        0.3172778402767157,
        0.0,
        0.015863892013835784,
        -3.965973003458946e-05,
    ],
    [
        0.5769102538275823,
        2.0,
        0.40208452693776586,
        0.0009197891108657652,
        0.8170785196831118,
        0.49370389358473094,
        0.7115448730862088,
        0.8557724365431044,
        -0.43334296511692094,
        0.33532561155305773,
        -0.23143605072639245,
        -0.12768954602591334,
        0.16555156004242563,
        0.12433834035558258,
        0.28696241563406677,
        -0.4886167199353489,
    ],
    [
        1.6664443678514085,
        2.0,
        0.42018453469313044,
        0.6314361061322901,
        1.6695369666905644,
        0.9721851600654885,
        0.16677781607429576,
        0.5833889080371479,
        -0.15002000956223444,
        0.6196842488413016,
        0.07046415145377223,
        1.0554907477520803,
        0.6024478306498428,
        0.1718537880373571,
        0.3615169172593472,
        -0.06829694410062265,
    ],
    [
        0.2784326899569448,
        2.0,
        0.9349610941866503,
        0.9236765847577346,
        0.7036302623970896,
        0.25905149924777976,
        0.8607836550215275,
        0.9303918275107638,
        -0.8978830755780096,
        0.934523679728048,
        -0.0031419763151374997,
        0.6451638414019722,
        0.2420897603161028,
        0.8036087750654392,
        0.8694731942342623,
        -0.8495920111048298,
    ],
];

fn close(got: f64, expected: f64, tolerance: f64, what: &str) {
    let ok = if expected.is_infinite() {
        got == expected
    } else {
        (got - expected).abs() <= tolerance * expected.abs().max(1.0)
    };
    assert!(ok, "{what}: {got:e} vs ipctk {expected:e}");
}

#[test]
fn mollifiers_and_mu_blend_equal_ipctk() {
    for row in &MOLLIFIERS {
        let &[y, eps_v, mu_s, mu_k, ref expected @ ..] = row;
        let got = [
            smooth_friction_f0(y, eps_v),
            smooth_friction_f1(y, eps_v),
            smooth_friction_f2(y, eps_v),
            smooth_friction_f1_over_x(y, eps_v),
            smooth_friction_f2_x_minus_f1_over_x3(y, eps_v),
            smooth_mu(y, mu_s, mu_k, eps_v),
            smooth_mu_derivative(y, mu_s, mu_k, eps_v),
            smooth_mu_f0(y, mu_s, mu_k, eps_v),
            smooth_mu_f1(y, mu_s, mu_k, eps_v),
            smooth_mu_f2(y, mu_s, mu_k, eps_v),
            smooth_mu_f1_over_x(y, mu_s, mu_k, eps_v),
            smooth_mu_f2_x_minus_mu_f1_over_x3(y, mu_s, mu_k, eps_v),
        ];
        for (k, (&g, &e)) in got.iter().zip(expected).enumerate() {
            close(g, e, 1e-12, &format!("function {k} at y = {y:e}, eps_v = {eps_v:e}"));
        }
    }
}

#[test]
fn smooth_mu_f0_at_rest_is_smooth_mu_f0_at_zero_bit_for_bit() {
    for mu_s in [0.0_f64, 0.1, 0.5, 1.3] {
        for mu_k in [0.0_f64, 0.2, 0.5, 0.9] {
            for eps_v in [1e-9_f64, 1e-3, 0.7, 3.0] {
                assert_eq!(
                    smooth_mu_f0_at_rest(mu_s, mu_k, eps_v).to_bits(),
                    smooth_mu_f0(0.0_f64, mu_s, mu_k, eps_v).to_bits(),
                    "mu_s {mu_s}, mu_k {mu_k}, eps_v {eps_v}"
                );
            }
        }
    }
}

mod tutorial {
    //! Friction collisions and the friction potential equal ipctk 1.6.1's on the tutorial
    //! bunny (squashed y *= 0.01, dhat 1e-3, kappa 100, eps_v 1e-3) with one coefficient, with
    //! static/kinetic coefficients and with per-vertex ones, and on two-cubes-close (dhat 0.1,
    //! dmin 1e-3, kappa 10, eps_v 1e-2).

    use diffipc::Error;
    use diffipc::broad_phase::BroadPhaseMethod;
    use diffipc::collisions::Collisions;
    use diffipc::friction::{DiffWrt, FrictionCoefficients, FrictionCollisions, FrictionPotential};
    use diffipc::linalg::PSDProjectionMethod;
    use diffipc::mesh::{CollisionMesh, edges, read_mesh};
    use diffipc::potentials::BarrierPotential;
    use diffipc::scalar::Derivatives;
    use faer::sparse::SparseColMat;

    /// ipctk on the same arrays: `NormalCollisions.build(mesh, X, dhat, dmin)`,
    /// `TangentialCollisions.build(mesh, X, C, BarrierPotential(dhat, kappa), mu...)`,
    /// `FrictionPotential(eps_v)` at the velocities `v[k] = scale sin(0.7 k + 0.3)` (flat
    /// row-major index k): number of friction collisions, sum of normal_force_magnitude,
    /// sum of mu_s + 2 mu_k, value, |gradient|, |hessian|_F (NONE), |hessian|_F (CLAMP).
    /// The gradient and Hessian were also compared entrywise (see the commit message).
    struct Expected {
        count: usize,
        normal_force_sum: f64,
        mu_sum: f64,
        value: f64,
        gradient_norm: f64,
        hessian_norm: f64,
        clamped_hessian_norm: f64,
    }

    const fn e(
        count: usize,
        normal_force_sum: f64,
        mu_sum: f64,
        value: f64,
        gradient_norm: f64,
        hessian_norm: f64,
        clamped_hessian_norm: f64,
    ) -> Expected {
        Expected { count, normal_force_sum, mu_sum, value, gradient_norm, hessian_norm, clamped_hessian_norm }
    }

    const BUNNY_MU: Expected = e(
        8191,
        0.003968492377165136,
        12286.5,
        2.7500808472680955e-06,
        0.00011269513273037672,
        0.16591884143302246,
        0.16591884143302246,
    );
    const BUNNY_STATIC_KINETIC: Expected = e(
        8191,
        0.003968492377165138,
        9010.100000001386,
        1.6255113783735779e-06,
        6.983039583024063e-05,
        0.11924531095557099,
        0.11949358808006187,
    );
    const BUNNY_PER_VERTEX: Expected = e(
        8191,
        0.003968492377165162,
        6434.61718490734,
        1.3146104118892578e-06,
        5.693562091284351e-05,
        0.09118508910081057,
        0.09118508910081057,
    );
    const CUBES_STATIC_KINETIC: Expected = e(
        428,
        17.88822965961452,
        470.80000000000354,
        0.1201574622122279,
        2.0602738138208543,
        374.7312899424218,
        376.053259331362,
    );

    pub struct Scene {
        pub mesh: CollisionMesh,
        pub vertices: Vec<f64>,
        pub collisions: Collisions,
        pub barrier: BarrierPotential,
        pub velocities: Vec<f64>,
        pub eps_v: f64,
    }

    fn scene(name: &str, squash: bool, dhat: f64, dmin: f64, kappa: f64, eps_v: f64, speed: f64) -> Scene {
        let surface = read_mesh(format!("{}/../shared/data/meshes/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let mesh = CollisionMesh::new(surface.vertices.clone(), 3, edges(&surface.faces), surface.faces).unwrap();
        let mut vertices = surface.vertices;
        if squash {
            vertices.iter_mut().skip(1).step_by(3).for_each(|y| *y *= 0.01);
        }
        let collisions = Collisions::build(&mesh, &vertices, dhat, dmin, BroadPhaseMethod::default()).unwrap();
        let velocities = (0..vertices.len()).map(|k| speed * (0.7 * k as f64 + 0.3).sin()).collect();
        let barrier = BarrierPotential::new(dhat).unwrap().with_stiffness(kappa);
        Scene { mesh, vertices, collisions, barrier, velocities, eps_v }
    }

    /// The tutorial bunny.
    pub fn bunny() -> Scene {
        scene("bunny.ply", true, 1e-3, 0.0, 100.0, 1e-3, 1e-3)
    }

    fn cubes() -> Scene {
        scene("two-cubes-close.ply", false, 0.1, 1e-3, 10.0, 1e-2, 1e-2)
    }

    fn frobenius(h: &SparseColMat<usize, f64>) -> f64 {
        h.val().iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    fn close(got: f64, expected: f64, what: &str) {
        assert!((got - expected).abs() <= 1e-10 * expected.abs(), "{what}: {got:e} vs ipctk {expected:e}");
    }

    /// The friction collisions of `scene` with `coefficients`.
    fn friction_of(scene: &Scene, coefficients: FrictionCoefficients) -> FrictionCollisions {
        FrictionCollisions::build_with_coefficients(
            &scene.mesh,
            &scene.vertices,
            &scene.collisions,
            &scene.barrier,
            coefficients,
        )
        .unwrap()
    }

    fn check(scene: &Scene, coefficients: FrictionCoefficients, expected: &Expected) {
        let friction = friction_of(scene, coefficients);
        assert_eq!(friction.len(), expected.count);
        close(friction.iter().map(|c| c.normal_force).sum(), expected.normal_force_sum, "sum of normal forces");
        close(friction.iter().map(|c| c.mu_s + 2.0 * c.mu_k).sum(), expected.mu_sum, "sum of coefficients");
        for derivatives in [Derivatives::Handwritten, Derivatives::Autodiff] {
            let potential = FrictionPotential::new(scene.eps_v).unwrap().with_derivatives(derivatives);
            let (mesh, v) = (&scene.mesh, &scene.velocities);
            close(potential.value(&friction, mesh, v).unwrap(), expected.value, "value");
            let g = potential.gradient(&friction, mesh, v).unwrap();
            close(g.iter().map(|x| x * x).sum::<f64>().sqrt(), expected.gradient_norm, "gradient norm");
            let h = potential.hessian(&friction, mesh, v, PSDProjectionMethod::None).unwrap();
            close(frobenius(&h), expected.hessian_norm, "hessian norm");
            if derivatives == Derivatives::Handwritten {
                let h = potential.hessian(&friction, mesh, v, PSDProjectionMethod::Clamp).unwrap();
                close(frobenius(&h), expected.clamped_hessian_norm, "clamped hessian norm");
            }
        }
    }

    #[test]
    fn bunny_friction_equals_ipctk() {
        let bunny = bunny();
        let friction =
            FrictionCollisions::build(&bunny.mesh, &bunny.vertices, &bunny.collisions, 1e-3, 100.0, 0.5).unwrap();
        assert_eq!(
            [friction.vv().len(), friction.ev().len(), friction.ee().len(), friction.fv().len()],
            [9, 1123, 5742, 1317]
        );
        check(&bunny, FrictionCoefficients::Uniform { mu_s: 0.5, mu_k: 0.5 }, &BUNNY_MU);
        check(&bunny, FrictionCoefficients::Uniform { mu_s: 0.5, mu_k: 0.3 }, &BUNNY_STATIC_KINETIC);
        let mu_s: Vec<f64> = (0..bunny.mesh.num_vertices()).map(|i| 0.3 + 0.2 * (i as f64).sin()).collect();
        let mu_k: Vec<f64> = mu_s.iter().map(|m| 0.8 * m).collect();
        check(&bunny, FrictionCoefficients::PerVertex { mu_s: &mu_s, mu_k: &mu_k }, &BUNNY_PER_VERTEX);
    }

    #[test]
    fn two_cubes_friction_equals_ipctk() {
        check(&cubes(), FrictionCoefficients::Uniform { mu_s: 0.5, mu_k: 0.3 }, &CUBES_STATIC_KINETIC);
    }

    /// The assembled value (which reads the velocities without gathering each stencil) is the
    /// sum of the per-collision energies that autodiff differentiates, with static and kinetic
    /// coefficients and with some stencils at rest.
    #[test]
    fn assembled_value_is_the_sum_of_collision_energies() {
        use diffipc::collisions::Stencil;
        use diffipc::friction::FrictionCollision;
        use diffipc::scalar::Energy;
        /// The energies of `list` (stencils of N entries) summed in order, and how many of
        /// its stencils are at rest.
        fn energies<const N: usize>(
            potential: &FrictionPotential,
            list: &[FrictionCollision],
            v: &[f64],
        ) -> (f64, usize) {
            list.iter().fold((0.0, 0), |(sum, rest), c| {
                let x = c.gather::<N>(v);
                let value = Energy::<N>::value(&potential.collision_energy(c), &x);
                (sum + value, rest + usize::from(c.tangential_velocity(&x) == [0.0; 2]))
            })
        }
        let bunny = bunny();
        let (mesh, mut v) = (&bunny.mesh, bunny.velocities.clone());
        v.iter_mut().take(600).for_each(|x| *x = 0.0);
        let coefficients = FrictionCoefficients::Uniform { mu_s: 0.5, mu_k: 0.3 };
        let friction = friction_of(&bunny, coefficients);
        let potential = FrictionPotential::new(bunny.eps_v).unwrap();
        let parts = [
            energies::<6>(&potential, friction.vv(), &v),
            energies::<9>(&potential, friction.ev(), &v),
            energies::<12>(&potential, friction.ee(), &v),
            energies::<12>(&potential, friction.fv(), &v),
        ];
        let expected: f64 = parts.iter().map(|p| p.0).sum();
        assert!(parts.iter().map(|p| p.1).sum::<usize>() > 0, "no stencil at rest");
        let got = potential.value(&friction, mesh, &v).unwrap();
        assert!((got - expected).abs() <= 1e-13 * expected.abs(), "{got:e} vs {expected:e}");
    }

    /// Directional central differences of the assembled value and gradient match the
    /// assembled gradient and Hessian on the bunny (mixed static and kinetic contacts).
    #[test]
    fn bunny_gradient_and_hessian_match_finite_differences() {
        let bunny = bunny();
        let friction =
            FrictionCollisions::build(&bunny.mesh, &bunny.vertices, &bunny.collisions, 1e-3, 100.0, 0.5).unwrap();
        let potential = FrictionPotential::new(bunny.eps_v).unwrap();
        let (mesh, v) = (&bunny.mesh, &bunny.velocities);
        let g = potential.gradient(&friction, mesh, v).unwrap();
        let h = potential.hessian(&friction, mesh, v, PSDProjectionMethod::None).unwrap();
        let step = 1e-9;
        for seed in 0..3 {
            let direction: Vec<f64> = (0..v.len()).map(|k| (1.3 * k as f64 + seed as f64).cos()).collect();
            let shifted = |t: f64| -> Vec<f64> { v.iter().zip(&direction).map(|(a, d)| a + t * d).collect() };
            let value = |t: f64| potential.value(&friction, mesh, &shifted(t)).unwrap();
            let fd = (value(step) - value(-step)) / (2.0 * step);
            let exact: f64 = g.iter().zip(&direction).map(|(a, d)| a * d).sum();
            assert!((fd - exact).abs() <= 1e-6 * exact.abs(), "gradient: {fd:e} vs {exact:e}");
            let (up, down) = (
                potential.gradient(&friction, mesh, &shifted(step)).unwrap(),
                potential.gradient(&friction, mesh, &shifted(-step)).unwrap(),
            );
            let mut h_direction = vec![0.0; v.len()];
            let (cp, ri, val) = (h.symbolic().col_ptr(), h.symbolic().row_idx(), h.val());
            for j in 0..h.ncols() {
                for k in cp[j]..cp[j + 1] {
                    h_direction[ri[k]] += val[k] * direction[j];
                }
            }
            let scale = h_direction.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let error = up
                .iter()
                .zip(&down)
                .zip(&h_direction)
                .map(|((a, b), e)| ((a - b) / (2.0 * step) - e).abs())
                .fold(0.0, f64::max);
            assert!(error <= 1e-5 * scale, "hessian: error {error:e} of {scale:e}");
        }
    }

    /// `J d` of a sparse matrix.
    fn times(j: &SparseColMat<usize, f64>, d: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; j.nrows()];
        let (cp, ri, val) = (j.symbolic().col_ptr(), j.symbolic().row_idx(), j.val());
        for c in 0..j.ncols() {
            for k in cp[c]..cp[c + 1] {
                out[ri[k]] += val[k] * d[c];
            }
        }
        out
    }

    fn max_abs(x: impl IntoIterator<Item = f64>) -> f64 {
        x.into_iter().fold(0.0, |m, a| m.max(a.abs()))
    }

    /// On two-cubes-close with the lagged positions moved off the build state and twice the
    /// stiffness: directional central differences of the assembled force match its Jacobians
    /// with respect to the lagged displacements and the velocities; the rest-position Jacobian
    /// equals the lagged-displacement one; handwritten == autodiff assembled; and at the build
    /// state the force is minus the gradient and its velocity Jacobian minus the Hessian.
    #[test]
    fn cubes_force_jacobians_match_finite_differences() {
        let cubes = cubes();
        let (mesh, v) = (&cubes.mesh, &cubes.velocities);
        let rest = mesh.rest_positions().to_vec();
        let dmin = cubes.collisions.dmin();
        let coefficients = FrictionCoefficients::Uniform { mu_s: 0.5, mu_k: 0.3 };
        let friction = friction_of(&cubes, coefficients);
        let potential = FrictionPotential::new(cubes.eps_v).unwrap();
        let at_build: Vec<f64> = cubes.vertices.iter().zip(&rest).map(|(x, r)| x - r).collect();
        let f = potential.force(&friction, mesh, &rest, &at_build, v, &cubes.barrier, dmin, false).unwrap();
        let g = potential.gradient(&friction, mesh, v).unwrap();
        assert!(max_abs(f.iter().zip(&g).map(|(a, b)| a + b)) <= 1e-13 * max_abs(g.iter().copied()));
        let jv =
            potential.force_jacobian(&friction, mesh, &rest, &at_build, v, &cubes.barrier, DiffWrt::Velocities, dmin);
        let h = potential.hessian(&friction, mesh, v, PSDProjectionMethod::None).unwrap();
        let d: Vec<f64> = (0..v.len()).map(|k| (0.9 * k as f64).sin()).collect();
        let (jd, hd) = (times(&jv.unwrap(), &d), times(&h, &d));
        assert!(max_abs(jd.iter().zip(&hd).map(|(a, b)| a + b)) <= 1e-12 * max_abs(hd.iter().copied()));

        let barrier = cubes.barrier.with_stiffness(2.0 * cubes.barrier.stiffness);
        let u: Vec<f64> = at_build.iter().enumerate().map(|(k, a)| a + 1e-3 * (1.3 * k as f64).cos()).collect();
        let force =
            |u: &[f64], v: &[f64]| potential.force(&friction, mesh, &rest, u, v, &barrier, dmin, false).unwrap();
        let jacobian =
            |p: FrictionPotential, wrt| p.force_jacobian(&friction, mesh, &rest, &u, v, &barrier, wrt, dmin).unwrap();
        let autodiff = potential.with_derivatives(Derivatives::Autodiff);
        for (wrt, step) in [(DiffWrt::LaggedDisplacements, 1e-7), (DiffWrt::Velocities, 1e-8)] {
            let j = jacobian(potential, wrt);
            let jd = times(&j, &d);
            let scale = max_abs(jd.iter().copied());
            let ad = times(&jacobian(autodiff, wrt), &d);
            assert!(max_abs(jd.iter().zip(&ad).map(|(a, b)| a - b)) <= 1e-10 * scale, "{wrt:?}: autodiff");
            let shifted = |base: &[f64], t: f64| -> Vec<f64> { base.iter().zip(&d).map(|(a, b)| a + t * b).collect() };
            let (up, down) = if wrt == DiffWrt::Velocities {
                (force(&u, &shifted(v, step)), force(&u, &shifted(v, -step)))
            } else {
                (force(&shifted(&u, step), v), force(&shifted(&u, -step), v))
            };
            let error = max_abs(up.iter().zip(&down).zip(&jd).map(|((a, b), e)| (a - b) / (2.0 * step) - e));
            assert!(error <= 1e-5 * scale, "{wrt:?}: error {error:e} of {scale:e}");
        }
        let (jr, ju) = (jacobian(potential, DiffWrt::RestPositions), jacobian(potential, DiffWrt::LaggedDisplacements));
        assert_eq!(jr.val(), ju.val());
    }

    #[test]
    fn bad_input_names_the_argument() {
        let bunny = bunny();
        let (mesh, x, c) = (&bunny.mesh, &bunny.vertices, &bunny.collisions);
        let name = |e: Error| match e {
            Error::Shape { name, .. } | Error::OutOfRange { name, .. } | Error::NotFinite { name, .. } => name,
            other => panic!("unexpected error {other:?}"),
        };
        assert_eq!(name(FrictionCollisions::build(mesh, x, c, 1e-3, 100.0, -0.1).unwrap_err()), "mu");
        assert_eq!(name(FrictionCollisions::build(mesh, x, c, 1e-3, 100.0, f64::NAN).unwrap_err()), "mu");
        let b = BarrierPotential::new(1e-3).unwrap();
        let negative = FrictionCoefficients::Uniform { mu_s: 0.5, mu_k: -1.0 };
        assert_eq!(name(FrictionCollisions::build_with_coefficients(mesh, x, c, &b, negative).unwrap_err()), "mu_k");
        let short = [0.5; 3];
        let per_vertex = FrictionCoefficients::PerVertex { mu_s: &short, mu_k: &short };
        assert_eq!(name(FrictionCollisions::build_with_coefficients(mesh, x, c, &b, per_vertex).unwrap_err()), "mu_s");
        assert_eq!(
            name(FrictionCollisions::build(mesh, &x[..x.len() - 3], c, 1e-3, 100.0, 0.5).unwrap_err()),
            "vertices"
        );
        assert_eq!(name(FrictionPotential::new(0.0).unwrap_err()), "eps_v");
        assert_eq!(name(FrictionPotential::new(-1e-3).unwrap_err()), "eps_v");

        // A collision set built on another mesh, and friction collisions used with another mesh.
        let other = cubes();
        assert_eq!(
            name(FrictionCollisions::build(&other.mesh, &other.vertices, c, 1e-3, 100.0, 0.5).unwrap_err()),
            "mesh"
        );
        let friction = FrictionCollisions::build(mesh, x, c, 1e-3, 100.0, 0.5).unwrap();
        let potential = FrictionPotential::new(1e-3).unwrap();
        assert_eq!(name(potential.value(&friction, &other.mesh, &other.velocities).unwrap_err()), "mesh");
        let v = &bunny.velocities;
        assert_eq!(name(potential.gradient(&friction, mesh, &v[..v.len() - 1]).unwrap_err()), "velocities");
        assert_eq!(
            name(potential.hessian(&friction, mesh, &v[3..], PSDProjectionMethod::Clamp).unwrap_err()),
            "velocities"
        );
        let broken = FrictionPotential { eps_v: -1.0, ..potential };
        assert_eq!(name(broken.value(&friction, mesh, v).unwrap_err()), "eps_v");

        // The force and its Jacobian: every array of the mesh's shape, the mesh the set was
        // built for, dmin >= 0, eps_v > 0.
        let rest = mesh.rest_positions();
        let u: Vec<f64> = x.iter().zip(rest).map(|(a, r)| a - r).collect();
        let force = |p: &FrictionPotential, m: &CollisionMesh, r: &[f64], u: &[f64], v: &[f64], dmin: f64| {
            name(p.force(&friction, m, r, u, v, &b, dmin, false).unwrap_err())
        };
        let jacobian = |r: &[f64], u: &[f64], v: &[f64]| {
            name(potential.force_jacobian(&friction, mesh, r, u, v, &b, DiffWrt::RestPositions, 0.0).unwrap_err())
        };
        assert_eq!(force(&potential, mesh, &rest[3..], &u, v, 0.0), "rest_positions");
        assert_eq!(force(&potential, mesh, rest, &u[1..], v, 0.0), "lagged_displacements");
        assert_eq!(force(&potential, mesh, rest, &u, &v[3..], 0.0), "velocities");
        assert_eq!(force(&potential, mesh, rest, &u, v, -1.0), "dmin");
        assert_eq!(force(&broken, mesh, rest, &u, v, 0.0), "eps_v");
        assert_eq!(force(&potential, &other.mesh, &other.vertices, &other.vertices, &other.velocities, 0.0), "mesh");
        assert_eq!(jacobian(&rest[3..], &u, v), "rest_positions");
        assert_eq!(jacobian(rest, &u, &v[..3]), "velocities");
    }
}
