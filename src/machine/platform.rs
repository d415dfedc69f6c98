//! The 3UPU/UP stabilising platform: leg geometry, the actuator Jacobian, and the leg forces by
//! the principle of virtual work.
//!
//! Frames (docs/model.md): the deck S carries the base joints `B_i`; the top platform T sits at
//! `(0, 0, h)` in S with `R_ST = Rx(a)·Ry(b)` and carries the top joints `T_i`. The platform
//! coordinates are `X = (h, a, b)`. Leg `i` runs from `B_i` to `T_i`: `L_i = (0, 0, h) + R_ST·T_i − B_i`.
//! Each leg has a lower and an upper slender part. The leg forces follow from
//! `δXᵀ·(J_qᵀ·F + Σ_k J_kᵀ·W_k) = 0` over the top platform, the six leg parts and the gangway's
//! load, with `W_k` each body's applied-plus-inertial wrench (absolute accelerations, so the
//! deck's motion is in them) and `J_k` its Jacobian with respect to X at a fixed deck.

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

use crate::math::{acceleration_of, constant, lane_values, rate_of, rotation_xy, spin_in_fixed_frame, value_of, FrameMotion, Jet, LaneJet, Lanes, Number, TimeJet, Trajectory, Value, LANES};
use super::jacobian_condition::{checked_inverse, checked_inverse_on_lanes, refined_solution};
pub use super::jacobian_condition::MAX_CONDITION;
use super::parameters::Parameters;

/// The platform's joint positions.
#[derive(Clone, Copy, Debug)]
pub struct PlatformGeometry {
    /// Base joints `B_i` in S (m).
    pub base_joints: [Vector3<f64>; 3],
    /// Top joints `T_i` in T (m).
    pub top_joints: [Vector3<f64>; 3],
}

/// Leg vectors, lengths and axes at one platform pose.
#[derive(Clone, Copy, Debug)]
pub struct Legs {
    /// `L_i` from base joint to top joint, in S (m).
    pub vectors: [Vector3<f64>; 3],
    /// Joint-to-joint lengths `l_i` (m).
    pub lengths: [f64; 3],
    /// Unit axes `s_i = L_i / l_i`, in S.
    pub axes: [Vector3<f64>; 3],
    /// The actuator Jacobian `J_q = ∂l/∂X`: row i is leg i, columns h (m/m), a, b (m/rad).
    pub jacobian: Matrix3<f64>,
}

/// A vector and its first and second time derivatives relative to the deck, in S.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moving {
    /// Value (m, or unit for a direction).
    pub value: Vector3<f64>,
    /// First time derivative (per s).
    pub rate: Vector3<f64>,
    /// Second time derivative (per s²).
    pub acceleration: Vector3<f64>,
}

impl Moving {
    pub(super) fn of(v: &Vector3<Jet>) -> Moving {
        Moving { value: value_of(v), rate: rate_of(v), acceleration: acceleration_of(v) }
    }
}

/// The motion of one leg's parts relative to the deck.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegMotion {
    /// Unit axis `s_i` from base joint to top joint.
    pub axis: Moving,
    /// Joint-to-joint length l_i (m), rate (m/s), acceleration (m/s²).
    pub length: Trajectory,
    /// Centre of mass of the lower part (m).
    pub lower_centre: Moving,
    /// Centre of mass of the upper part (m).
    pub upper_centre: Moving,
}

/// The gangway's wrench on the top platform: force, and moment about the T origin, in T (one
/// state's, or several states' on SIMD lanes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench<V: Value = f64> {
    /// Force (N), in T.
    pub force: Vector3<V>,
    /// Moment about the T origin (N·m), in T.
    pub moment: Vector3<V>,
}

/// A platform pose whose leg forces are not defined.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum PlatformError {
    /// The actuator Jacobian is singular (its condition number exceeds [`MAX_CONDITION`]).
    #[error("the actuator Jacobian J_q is singular (condition number {condition:e} above 1e12)")]
    SingularJacobian { condition: f64 },
}

/// Turns and lifts of the top platform (in S) for unit changes of h, a and b.
fn virtual_motions<V: Value>(rotation: &Matrix3<V>) -> ([Vector3<V>; 3], [Vector3<V>; 3]) {
    ([Vector3::zeros(), Vector3::x(), rotation * Vector3::y()], [Vector3::z(), Vector3::zeros(), Vector3::zeros()])
}

/// Where a pose puts every body of the platform, in S, relative to the deck; on time jets it
/// carries their rates and accelerations. `N` legs: three for the 3UPU/UP, six for the hexapod.
#[derive(Clone, Copy, Debug)]
pub struct Poses<S: nalgebra::Scalar, const N: usize = 3> {
    /// `R_ST`.
    pub rotation: Matrix3<S>,
    /// The top platform's centre of mass (m).
    pub top_centre: Vector3<S>,
    /// Leg axes `s_i`.
    pub axes: [Vector3<S>; N],
    /// Leg lengths `l_i` (m).
    pub lengths: [S; N],
}

impl<S: nalgebra::Scalar + Copy, const N: usize> Poses<S, N> {
    /// The same pose with every number turned by `f` (to another scalar).
    pub fn map<T: nalgebra::Scalar>(&self, f: impl Fn(S) -> T) -> Poses<T, N> {
        Poses {
            rotation: self.rotation.map(&f),
            top_centre: self.top_centre.map(&f),
            axes: self.axes.map(|axis| axis.map(&f)),
            lengths: self.lengths.map(&f),
        }
    }
}

impl<S: Number> Poses<S> {
    /// Centre of mass of leg `i`'s lower part, `B_i + d_leg_lower·s_i` (m).
    pub fn lower_centre(&self, geometry: &PlatformGeometry, p: &Parameters, i: usize) -> Vector3<S> {
        geometry.base_joints[i].map(S::from) + self.axes[i].map(|c| c * p.d_leg_lower)
    }

    /// Centre of mass of leg `i`'s upper part, `B_i + (l_i − d_leg_upper)·s_i` (m).
    pub fn upper_centre(&self, geometry: &PlatformGeometry, p: &Parameters, i: usize) -> Vector3<S> {
        let along = self.lengths[i] - p.d_leg_upper;
        geometry.base_joints[i].map(S::from) + self.axes[i].map(|c| c * along)
    }
}

/// The platform's pose on time jets.
pub type PlatformPose = Poses<Jet>;

impl PlatformGeometry {
    pub fn new(p: &Parameters) -> PlatformGeometry {
        let circle = |radius: f64, k: usize| {
            let angle = p.leg_angles_deg[k].to_radians();
            Vector3::new(radius * angle.cos(), radius * angle.sin(), 0.0)
        };
        PlatformGeometry {
            base_joints: std::array::from_fn(|k| circle(p.r_base, k)),
            top_joints: std::array::from_fn(|k| circle(p.r_top, k)),
        }
    }

    /// Every body's place at platform coordinates `x = (h, a, b)`: plain numbers, or time jets
    /// for their rates and accelerations.
    pub fn poses<S: Number>(&self, p: &Parameters, x: [S; 3]) -> Poses<S> {
        let [h, a, b] = x;
        let rotation = rotation_xy(a, b);
        // `R·v` for a constant v, as scalar multiples of R's columns (cheaper on dual numbers).
        let rotate = |v: &Vector3<f64>| -> Vector3<S> {
            Vector3::from_fn(|r, _| rotation[(r, 0)] * v.x + rotation[(r, 1)] * v.y + rotation[(r, 2)] * v.z)
        };
        let base = |i: usize| self.base_joints[i].map(S::from);
        let mut top_centre = rotation.column(2).map(|c| c * p.top_cg_z);
        top_centre.z += h;
        let vectors: [Vector3<S>; 3] = std::array::from_fn(|i| {
            let mut v = rotate(&self.top_joints[i]) - base(i);
            v.z += h;
            v
        });
        let lengths: [S; 3] = std::array::from_fn(|i| vectors[i].dot(&vectors[i]).sqrt());
        let axes: [Vector3<S>; 3] = std::array::from_fn(|i| {
            let inverse = lengths[i].recip();
            vectors[i].map(|c| c * inverse)
        });
        Poses { rotation, top_centre, axes, lengths }
    }

    /// Legs and the actuator Jacobian at `x = (h, a, b)` (m, rad).
    pub fn legs(&self, p: &Parameters, x: [f64; 3]) -> Legs {
        let at = self.poses(p, x);
        let changes = self.virtual_leg_changes(&at.rotation);
        let jacobian = Matrix3::from_fn(|i, k| at.axes[i].dot(&changes[k][i]));
        Legs { vectors: std::array::from_fn(|i| at.axes[i] * at.lengths[i]), lengths: at.lengths, axes: at.axes, jacobian }
    }

    /// The virtual displacements of X with the deck fixed, in closed form: δh lifts T along z_S,
    /// δa turns it about x_S, δb about y_T (the universal joint's axes). Returns, per coordinate,
    /// the lift and the turn of T, and the change of every leg vector `∂L_i/∂X_k` (in S).
    fn virtual_leg_changes<V: Value>(&self, rotation: &Matrix3<V>) -> [[Vector3<V>; 3]; 3] {
        let (turns, lifts) = virtual_motions(rotation);
        let top_joints = self.top_joints.map(|joint| rotation * joint.map(constant::<V>));
        std::array::from_fn(|k| std::array::from_fn(|i| lifts[k] + turns[k].cross(&top_joints[i])))
    }

    /// Every leg's axis, length and part centres with their time derivatives relative to the
    /// deck, for platform coordinates `x` (h, a, b) as time jets.
    pub fn leg_motion(&self, p: &Parameters, x: [Jet; 3]) -> [LegMotion; 3] {
        let moving = self.poses(p, x);
        std::array::from_fn(|i| LegMotion {
            axis: Moving::of(&moving.axes[i]),
            length: Trajectory::from(moving.lengths[i]),
            lower_centre: Moving::of(&moving.lower_centre(self, p, i)),
            upper_centre: Moving::of(&moving.upper_centre(self, p, i)),
        })
    }

    /// Leg forces F_i (N, positive pushing the platforms apart) by virtual work, for the
    /// platform's pose `moving` (from [`PlatformGeometry::poses`] on time jets relative to the
    /// deck), the deck's own motion `deck` (its twist and acceleration in S), gravity in S
    /// (m/s²), and the gangway's load on the top platform.
    pub fn leg_forces(
        &self,
        p: &Parameters,
        deck: &FrameMotion,
        gravity: &Vector3<f64>,
        moving: &PlatformPose,
        load: &Wrench,
    ) -> Result<([f64; 3], Legs), PlatformError> {
        let wrenches = body_wrenches(p, &self.base_joints, deck, gravity, moving);
        let r = value_of(&moving.rotation);
        let lengths = moving.lengths.map(|l| l.re);
        let axes: [Vector3<f64>; 3] = std::array::from_fn(|i| value_of(&moving.axes[i]));
        let (jacobian, generalized) = self.virtual_work(p, &r, &lengths, &axes, &wrenches, load);
        let inverse = checked_inverse(&jacobian).map_err(|condition| PlatformError::SingularJacobian { condition })?;
        let legs = Legs { vectors: std::array::from_fn(|i| axes[i] * lengths[i]), lengths, axes, jacobian };
        let solution = refined_solution(&jacobian, &inverse, &generalized);
        Ok(([solution[0], solution[1], solution[2]], legs))
    }

    /// [`PlatformGeometry::leg_forces`] of the states on the lanes of `moving`, `deck`, `gravity`
    /// and `load`, each lane to the bit as the scalar call gives it for that lane's numbers. A
    /// lane whose Jacobian is refused has its error; the others have their forces (N). A lane
    /// marked in `skipped` (a state refused already, whose numbers may not be finite) is not
    /// checked: its result is a singular Jacobian, to be ignored.
    pub fn leg_forces_on_lanes(
        &self,
        p: &Parameters,
        deck: &FrameMotion<Lanes>,
        gravity: &Vector3<Lanes>,
        moving: &Poses<LaneJet>,
        load: &Wrench<Lanes>,
        skipped: [bool; LANES],
    ) -> [Result<[f64; 3], PlatformError>; LANES] {
        let wrenches = body_wrenches(p, &self.base_joints, deck, gravity, moving);
        let r = value_of(&moving.rotation);
        let lengths = moving.lengths.map(TimeJet::value);
        let axes: [Vector3<Lanes>; 3] = std::array::from_fn(|i| value_of(&moving.axes[i]));
        let (jacobian, generalized) = self.virtual_work(p, &r, &lengths, &axes, &wrenches, load);
        let (inverse, accepted) = checked_inverse_on_lanes(&jacobian, skipped);
        let solution = refined_solution(&jacobian, &inverse, &generalized).map(lane_values);
        std::array::from_fn(|k| {
            accepted[k].map_err(|condition| PlatformError::SingularJacobian { condition })?;
            Ok(std::array::from_fn(|i| solution[i][k]))
        })
    }

    /// The actuator Jacobian `J_q` and the generalized forces `Σ_k J_kᵀ·W_k` (N, N·m/rad) of the
    /// bodies' wrenches and the gangway's load over the virtual displacements of X with the deck
    /// fixed, at orientation `r` (`R_ST`), leg lengths (m) and unit axes (in S).
    ///
    /// Every virtual displacement moves T by a lift λ and a turn τ ([`virtual_motions`]: δh lifts
    /// along z_S, δa turns about x_S, δb about y_T), so the work of all the bodies and the load is
    /// that of their [`resultant`] (F, M) over (λ, τ): `F·λ + M·τ` for each coordinate.
    fn virtual_work<V: Value>(
        &self,
        p: &Parameters,
        r: &Matrix3<V>,
        lengths: &[V; 3],
        axes: &[Vector3<V>; 3],
        wrenches: &BodyWrenches<3, V>,
        load: &Wrench<V>,
    ) -> (Matrix3<V>, Vector3<V>) {
        let (force, moment) = resultant(p, r, &self.top_joints, lengths, axes, wrenches, load);
        let (turns, lifts) = virtual_motions(r);
        let changes = self.virtual_leg_changes(r);
        let jacobian = Matrix3::from_fn(|i, k| axes[i].dot(&changes[k][i]));
        let generalized = Vector3::from_fn(|k, _| force.dot(&lifts[k]) + moment.dot(&turns[k]));
        (jacobian, generalized)
    }
}

/// The resultant of the platform bodies' applied-plus-inertial wrenches and the gangway's load:
/// the force (N) and the moment about T's origin (N·m), in S, whose work over any lift λ and turn
/// τ of T with the deck fixed is the virtual work of them all; at orientation `r` (`R_ST`), for
/// legs to the top joints `top_joints` (in T, m) with lengths (m) and unit axes (in S), either
/// platform kind.
///
/// A lift and turn move each top joint by `δL_i = λ + τ × r_i` (`r_i = R_ST·T_i`), and a leg's
/// parts with it: the axis by `δs = (I − s·sᵀ)·δL/l`, the lower centre by `d_leg_lower·δs`, the
/// upper by `δL − d_leg_upper·δs`, both turning by `s × δs`. So a leg's virtual work is `g_i·δL_i`
/// with `g_i = f_upper + (I − s·sᵀ)·w/l` and `w = d_leg_lower·f_lower − d_leg_upper·f_upper +
/// (m_lower + m_upper) × s`: a force `g_i` at its top joint. The top platform's force acts at its
/// centre, the load (given in T) at T's origin.
pub(super) fn resultant<V: Value, const N: usize>(
    p: &Parameters,
    r: &Matrix3<V>,
    top_joints: &[Vector3<f64>; N],
    lengths: &[V; N],
    axes: &[Vector3<V>; N],
    wrenches: &BodyWrenches<N, V>,
    load: &Wrench<V>,
) -> (Vector3<V>, Vector3<V>) {
    let c = constant::<V>;
    let top_offset = r * Vector3::new(V::zero(), V::zero(), c(p.top_cg_z));
    let (top_force, top_moment) = wrenches.top;
    let mut force = top_force + r * load.force;
    let mut moment = top_moment + top_offset.cross(&top_force) + r * load.moment;
    for i in 0..N {
        let s = axes[i];
        let [lower, upper] = wrenches.legs[i];
        let w = lower.0 * c(p.d_leg_lower) - upper.0 * c(p.d_leg_upper) + (lower.1 + upper.1).cross(&s);
        let g = upper.0 + (w - s * s.dot(&w)) * (V::one() / lengths[i]);
        force += g;
        moment += (r * top_joints[i].map(c)).cross(&g);
    }
    (force, moment)
}

/// The applied-plus-inertial wrench of every platform body, in S: force (N), and moment about
/// its centre of mass (N·m); one state's, or several states' on SIMD lanes.
pub(super) struct BodyWrenches<const N: usize = 3, V: Value = f64> {
    /// The top platform.
    pub top: (Vector3<V>, Vector3<V>),
    /// Each leg's lower and upper part.
    pub legs: [[(Vector3<V>, Vector3<V>); 2]; N],
}

/// The applied-plus-inertial wrench of the top platform and of every leg part, in S, from
/// their absolute accelerations (the deck's motion `deck` included) and gravity in S (m/s²), for
/// legs from the base joints `base_joints` (in S, m): the same bodies on either platform kind.
pub(super) fn body_wrenches<J: TimeJet, const N: usize>(
    p: &Parameters,
    base_joints: &[Vector3<f64>; N],
    deck: &FrameMotion<J::Value>,
    gravity: &Vector3<J::Value>,
    moving: &Poses<J, N>,
) -> BodyWrenches<N, J::Value> {
    let c = constant::<J::Value>;
    let (w, dw) = (deck.angular_velocity, deck.angular_acceleration);
    // Absolute acceleration (in S) of a point fixed on the deck at `r`.
    let on_deck = |r: &Vector3<J::Value>| deck.acceleration + dw.cross(r) + w.cross(&w.cross(r));

    // The top platform: absolute angular velocity and acceleration in S.
    let r = value_of(&moving.rotation);
    let (relative_omega, relative_alpha) = spin_in_fixed_frame(&moving.rotation);
    let omega = w + relative_omega;
    let alpha = dw + relative_alpha + w.cross(&relative_omega);
    // Euler's equations in T, where the inertia is diagonal, turned back into S.
    let inertia = Vector3::from(p.I_top).map(c);
    let (omega_top, alpha_top) = (r.transpose() * omega, r.transpose() * alpha);
    let euler = inertia.component_mul(&alpha_top) + omega_top.cross(&inertia.component_mul(&omega_top));
    // Applied-plus-inertial wrench of every body in S: force, and moment about its centre.
    let centre = &moving.top_centre;
    let (centre, centre_rate, centre_acceleration) = (value_of(centre), rate_of(centre), acceleration_of(centre));
    let top_acceleration = on_deck(&centre) + w.cross(&centre_rate) * c(2.0) + centre_acceleration;
    let top = ((gravity - top_acceleration) * c(p.m_top), -(r * euler));
    let mut legs = [[(Vector3::zeros(), Vector3::zeros()); 2]; N];
    for (i, leg) in legs.iter_mut().enumerate() {
        // Both parts lie on the leg's axis: a part's centre is B_i + d·s_i with d = d_leg_lower
        // or l_i − d_leg_upper, so its absolute acceleration follows from the base joint's and
        // the axis' absolute derivatives ṡ_a = ṡ + ω × s, s̈_a = s̈ + 2·ω × ṡ + ω̇ × s + ω × (ω × s).
        let axis = &moving.axes[i];
        let (s, s_dot, s_ddot) = (value_of(axis), rate_of(axis), acceleration_of(axis));
        let s_dot_absolute = s_dot + w.cross(&s);
        let s_ddot_absolute = s_ddot + w.cross(&s_dot) * c(2.0) + dw.cross(&s) + w.cross(&w.cross(&s));
        let base = on_deck(&base_joints[i].map(c));
        let length = moving.lengths[i];
        let (l, l_dot, l_ddot) = (length.value(), length.rate(), length.acceleration());
        let upper = l - c(p.d_leg_upper);
        let lower_acceleration = base + s_ddot_absolute * c(p.d_leg_lower);
        let upper_acceleration = base + s_ddot_absolute * upper + s_dot_absolute * (c(2.0) * l_dot) + s * l_ddot;
        // A slender part: dH/dt = I·(s × s̈) about its centre of mass.
        let turning = s.cross(&s_ddot_absolute);
        *leg = [
            ((gravity - lower_acceleration) * c(p.m_leg_lower), turning * c(-p.I_leg_lower)),
            ((gravity - upper_acceleration) * c(p.m_leg_upper), turning * c(-p.I_leg_upper)),
        ];
    }
    BodyWrenches { top, legs }
}



#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn closed_form_jacobian_matches_dual_number_differentiation_of_the_leg_lengths() {
        let p = Parameters::default();
        let geometry = PlatformGeometry::new(&p);
        for x in [[0.65, 0.0, 0.0], [0.7, 0.1, -0.08], [0.6, -0.12, 0.15]] {
            let legs = geometry.legs(&p, x);
            for k in 0..3 {
                let seeded: [Dual64; 3] = std::array::from_fn(|j| Dual64::new(x[j], if j == k { 1.0 } else { 0.0 }));
                let lengths = geometry.poses(&p, seeded).lengths;
                for i in 0..3 {
                    assert!((legs.jacobian[(i, k)] - lengths[i].eps).abs() < 1e-14, "J[{i}][{k}]");
                }
            }
        }
    }

    #[test]
    fn leg_rates_are_the_jacobian_times_the_platform_rates_and_axes_stay_unit() {
        // l̇ = J_q·Ẋ, and a unit axis moves perpendicular to itself (s·ṡ = 0).
        let p = Parameters::default();
        let geometry = PlatformGeometry::new(&p);
        let (x, x_d) = ([0.66, 0.07, -0.05], [0.1, -0.2, 0.3]);
        let jets = std::array::from_fn(|k| crate::math::jet(x[k], x_d[k], 0.0));
        let legs = geometry.legs(&p, x);
        let rates = legs.jacobian * Vector3::from(x_d);
        for (i, leg) in geometry.leg_motion(&p, jets).iter().enumerate() {
            assert!((leg.length.rate - rates[i]).abs() < 1e-14);
            assert!((leg.axis.value.norm() - 1.0).abs() < 1e-15 && leg.axis.value.dot(&leg.axis.rate).abs() < 1e-15);
            assert!((leg.upper_centre.value - leg.lower_centre.value).norm() > 0.0);
        }
    }

    #[test]
    fn a_level_platform_has_legs_of_equal_length() {
        let p = Parameters::default();
        let legs = PlatformGeometry::new(&p).legs(&p, [p.h0, 0.0, 0.0]);
        let expected = (p.h0 * p.h0 + (p.r_base - p.r_top).powi(2)).sqrt();
        assert!(legs.lengths.iter().all(|l| (l - expected).abs() < 1e-15), "{:?}", legs.lengths);
    }
}
