//! A smooth motion of the whole machine in time: the deck's six coordinates, the top platform
//! (levelled, commanded in three or six coordinates, or held still in the world) and the
//! gangway's four joints, each a sinusoid `centre + amplitude·sin(frequency·t + phase)`. On any
//! scalar, so that dual numbers in time give exact rates and accelerations; the top platform's
//! pose in the world W comes from tests/common/forward_kinematics.rs (docs/model.md's definitions,
//! no code of `src/`). A test crate that uses this module declares that one as `forward_kinematics`
//! and tests/common/gangway_energy.rs as `independent` (whose bodies it carries on T).
#![allow(dead_code)]

use gangway::{DeckMotion, GangwayState, PlatformCommand, State, Trajectory};
use nalgebra::{Matrix3, Vector3};
use num_dual::{DualNum, HyperDual64};

use crate::forward_kinematics;

/// `centre + amplitude·sin(frequency·t + phase)`: frequency in rad/s, phase in rad, centre and
/// amplitude in the coordinate's unit (m or rad).
#[derive(Clone, Copy, Debug)]
pub struct Sinusoid {
    pub centre: f64,
    pub amplitude: f64,
    pub frequency: f64,
    pub phase: f64,
}

impl Sinusoid {
    /// The value at time `t` (s).
    pub fn at<S: DualNum<Primitive = f64> + Copy>(&self, t: S) -> S {
        (t * self.frequency + self.phase).sin() * self.amplitude + self.centre
    }

    /// The rate at time `t` (s): `amplitude·frequency·cos(frequency·t + phase)`.
    pub fn rate_at<S: DualNum<Primitive = f64> + Copy>(&self, t: S) -> S {
        (t * self.frequency + self.phase).cos() * (self.amplitude * self.frequency)
    }

    /// Value, rate and acceleration at time `t` (s).
    pub fn trajectory(&self, t: f64) -> Trajectory {
        let (s, c) = (self.frequency * t + self.phase).sin_cos();
        let w = self.frequency;
        Trajectory::new(self.centre + self.amplitude * s, self.amplitude * w * c, -self.amplitude * w * w * s)
    }
}

/// How the top platform T moves relative to the deck S.
#[derive(Clone, Copy, Debug)]
pub enum TopMotion {
    /// z_T kept vertical by docs/model.md's levelling angles, T's origin at (0, 0, h) in S.
    Level { h: Sinusoid },
    /// (0, 0, h) in S and `R_ST = Rx(a)·Ry(b)`: either kind.
    Commanded { h: Sinusoid, a: Sinusoid, b: Sinusoid },
    /// The hexapod's six coordinates (tx, ty, h, a, b, c): (tx, ty, h) in S, `R_ST = Rz(c)·Rx(a)·Ry(b)`.
    CommandedPose { x: [Sinusoid; 6] },
    /// The hexapod holding T still in W at (0, 0, h0) (m) with W's axes.
    Hold { h0: f64 },
}

/// The machine along a smooth motion.
#[derive(Clone, Copy, Debug)]
pub struct MachineTrajectory {
    /// surge, sway, heave (m), roll, pitch, yaw (rad): S's pose in W.
    pub deck: [Sinusoid; 6],
    pub top: TopMotion,
    /// γ, α (rad), l5, l_pp (m).
    pub joints: [Sinusoid; 4],
    /// The person's mass (kg).
    pub m_pp: f64,
}

impl MachineTrajectory {
    /// The deck S in W at time `t` (s): its origin (m) and `R_S` (S → W).
    pub fn deck_pose<S: DualNum<Primitive = f64> + Copy>(&self, t: S) -> (Vector3<S>, Matrix3<S>) {
        forward_kinematics::deck_pose(&self.deck.map(|c| c.at(t)))
    }

    /// T's six coordinates (tx, ty, h in m, a, b, c in rad) relative to S at time `t` (s), or
    /// `None` when T is held in W.
    pub fn coordinates<S: DualNum<Primitive = f64> + Copy>(&self, t: S) -> Option<[S; 6]> {
        let zero = S::from(0.0);
        match &self.top {
            TopMotion::Level { h } => {
                let (a, b) = forward_kinematics::levelling(&self.deck_pose(t).1);
                Some([zero, zero, h.at(t), a, b, zero])
            }
            TopMotion::Commanded { h, a, b } => Some([zero, zero, h.at(t), a.at(t), b.at(t), zero]),
            TopMotion::CommandedPose { x } => Some(x.map(|c| c.at(t))),
            TopMotion::Hold { .. } => None,
        }
    }

    /// T's coordinates at time `t` (s), each as [value, rate, acceleration], by hyper-dual time.
    pub fn coordinate_trajectories(&self, t: f64) -> Option<[[f64; 3]; 6]> {
        let x = self.coordinates(HyperDual64::new(t, 1.0, 1.0, 0.0))?;
        Some(x.map(|c| [c.re, c.eps1, c.eps1eps2]))
    }

    /// T in W at time `t` (s): its origin (m) and `R_T` (T → W).
    pub fn top_pose<S: DualNum<Primitive = f64> + Copy>(&self, t: S) -> (Vector3<S>, Matrix3<S>) {
        match (&self.top, self.coordinates(t)) {
            (TopMotion::Hold { h0 }, _) => {
                let (zero, one) = (S::from(0.0), S::from(1.0));
                (Vector3::new(zero, zero, S::from(*h0)), Matrix3::from_diagonal_element(one))
            }
            (_, Some(x)) => forward_kinematics::hexapod_top_pose(&self.deck.map(|c| c.at(t)), &x),
            (_, None) => unreachable!("only a held platform has no coordinates"),
        }
    }

    /// The deck's motion at time `t` (s): pose, rates and accelerations of its six coordinates.
    pub fn deck_motion(&self, t: f64) -> DeckMotion {
        let d = self.deck.map(|c| c.trajectory(t));
        DeckMotion { pose: d.map(|c| c.value), rate: d.map(|c| c.rate), acceleration: d.map(|c| c.acceleration) }
    }

    /// The gangway's joints and the person at time `t` (s).
    pub fn gangway(&self, t: f64) -> GangwayState {
        let [gamma, alpha, l5, l_pp] = self.joints.map(|c| c.trajectory(t));
        GangwayState { gamma, alpha, l5, l_pp, m_pp: self.m_pp }
    }

    /// The state the solver is given at time `t` (s).
    pub fn state(&self, t: f64) -> State {
        let platform = match &self.top {
            TopMotion::Level { h } => PlatformCommand::Level { h: h.trajectory(t) },
            TopMotion::Commanded { h, a, b } => PlatformCommand::Commanded { h: h.trajectory(t), a: a.trajectory(t), b: b.trajectory(t) },
            TopMotion::CommandedPose { x } => {
                let [tx, ty, h, a, b, c] = x.map(|c| c.trajectory(t));
                PlatformCommand::CommandedPose { tx, ty, h, a, b, c }
            }
            TopMotion::Hold { .. } => PlatformCommand::Hold,
        };
        State { t, deck: self.deck_motion(t), platform, gangway: self.gangway(t) }
    }
}

impl crate::independent::TopPlatformMotion for MachineTrajectory {
    fn pose<S: DualNum<Primitive = f64> + Copy>(&self, tau: S) -> (Vector3<S>, Matrix3<S>) {
        self.top_pose(tau)
    }
}
