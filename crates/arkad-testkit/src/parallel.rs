//! Parallel robots of the literature that the tests and the oracle example share.

use arkad::parallel::StewartPlatform;
use nalgebra::Vector3;

/// P. Dietmaier, "The Stewart-Gough platform of general geometry can have 40 real postures",
/// in J. Lenarčič & M. L. Husty (eds.), *Advances in Robot Kinematics: Analysis and Control*,
/// Kluwer 1998, pp. 7–16: the platform found by his deformation method, as published to six
/// decimals (base points `B`, platform points `p` in the platform frame, leg lengths `L`).
/// The same data are the test case "40 real roots by P. Dietmaier" of E. Martyushev's fkSGP
/// (github.com/martyushev/fkSGP, `test1_fkSGP`).
pub fn dietmaier() -> (StewartPlatform, [f64; 6]) {
    let b = [
        [0.0, 0.0, 0.0],
        [1.107915, 0.0, 0.0],
        [0.549094, 0.756063, 0.0],
        [0.735077, -0.223935, 0.525991],
        [0.514188, -0.526063, -0.368418],
        [0.590473, 0.094733, -0.205018],
    ];
    let p = [
        [0.0, 0.0, 0.0],
        [0.542805, 0.0, 0.0],
        [0.956919, -0.528915, 0.0],
        [0.665885, -0.353482, 1.402538],
        [0.478359, 1.158742, 0.107672],
        [-0.137087, -0.235121, 0.353913],
    ];
    let lengths = [1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071];
    let platform = StewartPlatform::new(
        "dietmaier-1998",
        b.map(Vector3::from),
        p.map(Vector3::from),
        [0.1, 3.0],
    )
    .expect("Dietmaier's platform is valid");
    (platform, lengths)
}
