//! The mathematics the machine is written in: time jets (a scalar with its exact first and
//! second time derivatives), the same on SIMD lanes (several states at once), rotations, the
//! sine and cosine and the arc tangent and arc sine that both paths share, and the motion of a
//! moving frame. Depends on nothing else in the crate.

mod arc_tangent;
mod eight_lanes;
mod finite;
mod frame_motion;
mod jet;
mod lanes;
#[cfg(test)]
mod last_place;
mod number;
mod rotation;
mod sine_cosine;
mod value;

pub use eight_lanes::{EightLaneMask, EightLanes};
pub use finite::{all_finite, finite_on_lanes, lanes_of_mask};
pub use frame_motion::{spin_in_fixed_frame, twist_in_own_frame, FrameMotion};
pub use lanes::{gathered, lane_values, on_lane, LaneJet, Lanes, LANES};
pub use number::{Differentiated, Number};
pub use value::{constant, Value};
pub use jet::{acceleration, acceleration_of, jet, rate, rate_of, value_of, Jet, TimeJet, Timed, Trajectory};
pub use sine_cosine::{sine_cosine, LARGEST_REDUCED};
pub use arc_tangent::{arc_sine, arc_tangent};
pub use rotation::{rotation_xy, rotation_zxy, rotation_zyx, rx, ry, rz, vee, vee_of_product_transposed, vee_of_transposed_product};
