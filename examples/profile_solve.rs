use std::hint::black_box;
use std::time::Instant;
use gangway::deck::DeckMotion;
use gangway::gangway::GangwayState;
use gangway::{Gangway, LoadModel, Parameters, PlatformCommand, State};
fn main() {
    let machine = Gangway::new(Parameters::default());
    let s = State { t: 0.0, deck: DeckMotion { pose: [0.3, -0.2, 0.8, 0.06, -0.03, 0.2], rate: [0.2, 0.1, 0.5, 0.05, 0.04, 0.01], acceleration: [0.1, -0.2, 0.9, -0.1, 0.05, 0.0] },
        platform: PlatformCommand::Level { h: [0.65, 0.0, 0.0] },
        gangway: GangwayState { gamma: [0.3, 0.05, -0.02], alpha: [0.1, -0.03, 0.04], l5: [2.2, 0.1, -0.05], l_pp: [1.1, 0.8, 0.0], m_pp: 80.0 } };
    let n = 200_000;
    let time = |name: &str, f: &dyn Fn()| { let t0 = Instant::now(); for _ in 0..n { f(); } println!("{name}: {:.0} ns", t0.elapsed().as_nanos() as f64 / n as f64); };
    time("solve", &|| { black_box(machine.solve(black_box(&s), LoadModel::Full).unwrap()); });
    time("deck rotation", &|| { black_box(black_box(&s).deck.rotation()); });
    time("platform coordinates", &|| { black_box(machine.platform_coordinates(black_box(&s)).unwrap()); });
    let x = machine.platform_coordinates(&s).unwrap();
    let p = machine.parameters();
    time("leg lengths", &|| { black_box(machine.geometry().leg_lengths(p, black_box(x.map(|j| j.re)))); });
    let w = gangway::platform::Wrench::default();
    let dm = gangway::moving_base::BaseMotion::still(); let gs = nalgebra::Vector3::new(0.0,0.0,-9.81);
    time("leg forces", &|| { black_box(machine.geometry().leg_forces(p, &dm, &gs, black_box(x), &w).unwrap()); });
    let base = gangway::moving_base::BaseMotion::still();
    let g = nalgebra::Vector3::new(0.0, 0.0, -9.81);
    time("gangway forces", &|| { black_box(machine.dynamics().forces(black_box(&s.gangway), &base, &g).unwrap()); });
}
