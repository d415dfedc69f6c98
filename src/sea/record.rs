//! The vessel's motion at O and the wave elevation at every time step of a run, synthesised from
//! the drawn components: by inverse FFTs when the run is long (O(log N) a sample), by phasors
//! advanced one complex product a step when it is short; both give the same numbers to
//! round-off, and [`evaluate`] (a sine and cosine per component) checks them.

use std::f64::consts::TAU;

use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;

use super::components::Components;
use crate::math::Trajectory;

/// Values per sample: each degree of freedom's value, rate and acceleration, then the elevation.
const CHANNELS: usize = 19;

/// Index of the wave elevation among a sample's channels.
const ELEVATION: usize = 18;

/// The motion of the vessel at O at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VesselSample {
    /// Surge, sway, heave (m), roll, pitch, yaw (rad), each with its rate and acceleration.
    pub motion: [Trajectory; 6],
    /// Wave elevation at O (m).
    pub elevation: f64,
}

/// Every time step's [`VesselSample`] of a run, a series per channel (each transform writes its
/// two channels' memory in order).
#[derive(Clone, Debug)]
pub struct SeaRecord {
    channels: Vec<Vec<f64>>,
}

/// How the record is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Inverse FFTs over the components' grid.
    Fft,
    /// Phasors advanced a complex product a step, re-set from the exact phase every
    /// [`RESYNC_STEPS`] steps.
    Phasors,
}

/// How often the phasors are re-set from their exact phase (steps): the products' round-off
/// grows with the steps since.
const RESYNC_STEPS: usize = 256;

/// The complex coefficient of channel `channel` for a component of frequency `omega` (rad/s)
/// and response `response`: the channel is Re(coefficient·e^{iωt}).
fn channel_coefficient(response: &[Complex64; 7], omega: f64, channel: usize) -> Complex64 {
    if channel == ELEVATION {
        return response[6];
    }
    let c = response[channel / 3];
    match channel % 3 {
        0 => c,
        1 => c * Complex64::new(0.0, omega),
        _ => c * (-omega * omega),
    }
}

fn sample_of(channels: &[f64; CHANNELS]) -> VesselSample {
    VesselSample {
        motion: std::array::from_fn(|k| Trajectory::new(channels[3 * k], channels[3 * k + 1], channels[3 * k + 2])),
        elevation: channels[ELEVATION],
    }
}

/// The motion at time `t` (s) summed component by component with a sine and cosine each: slow,
/// the reference the record is checked against.
pub fn evaluate(components: &Components, t: f64) -> VesselSample {
    let mut channels = [0.0; CHANNELS];
    for f in &components.frequencies {
        let phasor = Complex64::from_polar(1.0, f.omega * t);
        for (channel, value) in channels.iter_mut().enumerate() {
            *value += (channel_coefficient(&f.response, f.omega, channel) * phasor).re;
        }
    }
    sample_of(&channels)
}

impl SeaRecord {
    /// The record of `steps` steps after t = 0 (steps + 1 samples) by the cheaper method.
    pub fn synthesize(components: &Components, steps: u64) -> SeaRecord {
        SeaRecord::synthesize_by(components, steps, SeaRecord::cheaper_method(components, steps))
    }

    /// The method with the fewer floating-point operations: phasors cost about 60 per
    /// component and sample, FFTs about 5·M·log₂M for each of ten transforms of length M.
    pub fn cheaper_method(components: &Components, steps: u64) -> Method {
        let samples = (steps + 1) as f64;
        let phasors = 60.0 * samples * components.frequencies.len() as f64;
        let m = components.grid_size as f64;
        let fft = 10.0 * 5.0 * m * m.log2().max(1.0);
        if fft < phasors {
            Method::Fft
        } else {
            Method::Phasors
        }
    }

    /// The record of `steps` steps after t = 0 by `method`.
    pub fn synthesize_by(components: &Components, steps: u64, method: Method) -> SeaRecord {
        let samples = steps as usize + 1;
        assert!(samples <= components.grid_size, "the components' grid is shorter than the run");
        match method {
            Method::Fft => fft_record(components, samples),
            Method::Phasors => phasor_record(components, samples),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.channels[0].len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The sample of step `step` (t = step·time_step).
    pub fn sample(&self, step: usize) -> VesselSample {
        sample_of(&std::array::from_fn(|channel| self.channels[channel][step]))
    }

    /// The wave elevation at O (m) of every sample.
    pub fn elevations(&self) -> impl Iterator<Item = f64> + '_ {
        self.channels[ELEVATION].iter().copied()
    }
}

/// Two real channels per complex inverse FFT: channel a in the real part, b in the imaginary
/// part, each a Hermitian spectrum (c/2 at +m, c̄/2 at −m).
fn fft_record(components: &Components, samples: usize) -> SeaRecord {
    let m = components.grid_size;
    let mut channels = vec![Vec::new(); CHANNELS];
    let fft = FftPlanner::new().plan_fft_inverse(m);
    let mut buffer = vec![Complex64::new(0.0, 0.0); m];
    let mut scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    for first in (0..CHANNELS).step_by(2) {
        buffer.iter_mut().for_each(|x| *x = Complex64::new(0.0, 0.0));
        let pair = [Some(first), (first + 1 < CHANNELS).then_some(first + 1)];
        for f in &components.frequencies {
            let index = (f.grid_index % m as u64) as usize;
            let mirror = (m - index) % m;
            for (part, channel) in pair.iter().enumerate() {
                let Some(channel) = *channel else { continue };
                let c = channel_coefficient(&f.response, f.omega, channel) * 0.5;
                // Channel b rides in the imaginary part: i·(c/2 at +m, c̄/2 at −m).
                let unit = if part == 0 { Complex64::new(1.0, 0.0) } else { Complex64::new(0.0, 1.0) };
                buffer[index] += unit * c;
                buffer[mirror] += unit * c.conj();
            }
        }
        fft.process_with_scratch(&mut buffer, &mut scratch);
        channels[first] = buffer[..samples].iter().map(|value| value.re).collect();
        if let Some(second) = pair[1] {
            channels[second] = buffer[..samples].iter().map(|value| value.im).collect();
        }
    }
    SeaRecord { channels }
}

fn phasor_record(components: &Components, samples: usize) -> SeaRecord {
    let m = components.grid_size as u64;
    let coefficients: Vec<[Complex64; CHANNELS]> =
        components.frequencies.iter().map(|f| std::array::from_fn(|channel| channel_coefficient(&f.response, f.omega, channel))).collect();
    let steps: Vec<Complex64> = components.frequencies.iter().map(|f| exact_phasor(f.grid_index, 1, m)).collect();
    let mut phasors = vec![Complex64::new(1.0, 0.0); components.frequencies.len()];
    let mut record = vec![Vec::with_capacity(samples); CHANNELS];
    for n in 0..samples {
        if n % RESYNC_STEPS == 0 {
            for (phasor, f) in phasors.iter_mut().zip(&components.frequencies) {
                *phasor = exact_phasor(f.grid_index, n as u64, m);
            }
        }
        let mut channels = [0.0; CHANNELS];
        for (c, z) in coefficients.iter().zip(&phasors) {
            for (value, coefficient) in channels.iter_mut().zip(c) {
                *value += coefficient.re * z.re - coefficient.im * z.im;
            }
        }
        for (series, value) in record.iter_mut().zip(channels) {
            series.push(value);
        }
        for (phasor, step) in phasors.iter_mut().zip(&steps) {
            *phasor *= step;
        }
    }
    SeaRecord { channels: record }
}

/// e^{2πi·index·n/m}, the phase reduced in integers first (exact for any n).
fn exact_phasor(index: u64, n: u64, m: u64) -> Complex64 {
    let turns = ((index as u128 * n as u128) % m as u128) as f64 / m as f64;
    Complex64::from_polar(1.0, TAU * turns)
}
