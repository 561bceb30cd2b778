//! The simulator's true sensor models and their named profiles (the engine
//! knows nothing of them: it has its own, believed, models).

/// The simulator's true sensor models: how its camera and nose really
/// behave. All probabilities are in [0, 1]. Named apart from
/// `ferret_lang::model::SensorModel`, the model the engine *believes*
/// (declared in the domain): the two may differ, which is the point of a
/// noise sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct TrueSensor {
    /// The pan-tilt camera.
    pub camera: CameraModel,
    /// The electronic nose.
    pub nose: NoseModel,
}

/// The camera: detection, classification, mark detection.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraModel {
    /// Range in metres.
    pub range: f32,
    /// Horizontal field of view in radians (the pan unit turns the camera,
    /// so `look-at` and `look-around` see all around; this bounds what is
    /// seen while driving, looking ahead).
    pub fov: f32,
    /// Probability of detecting a visible object at distance 0.
    pub detect_near: f64,
    /// Probability of detecting a visible object at `range`; linear in between.
    pub detect_far: f64,
    /// Probability that the vision system never detects an object in an
    /// episode, wherever it is seen from (drawn once per object and episode).
    pub miss_object: f64,
    /// Probability that a camera reading of a valued feature (e.g. the
    /// shape) is another of the feature's declared values, uniformly among
    /// them (and that a `camera-equals` reading is flipped).
    pub misclassify: f64,
    /// Half-width in radians of the angular window around the marked side's
    /// direction from which the mark can be seen.
    pub mark_window: f32,
    /// Probability of missing a mark that is in view.
    pub mark_miss: f64,
    /// Probability of seeing a mark that is not there (or not in view).
    pub mark_false_positive: f64,
}

/// The electronic nose.
#[derive(Clone, Debug, PartialEq)]
pub struct NoseModel {
    /// The nose reads only within this distance of the object (metres).
    pub reach: f32,
    /// Probability that a reading within reach gives the true value
    /// (otherwise another of the feature's declared values, uniformly).
    pub accuracy: f64,
    /// Probability that a reading within reach is undetermined (u).
    pub undecided: f64,
}

impl TrueSensor {
    /// Perfect sensors: everything in range and in sight is detected and
    /// read correctly.
    pub fn perfect() -> TrueSensor {
        TrueSensor {
            camera: CameraModel {
                range: 8.0,
                fov: 120f32.to_radians(),
                detect_near: 1.0,
                detect_far: 1.0,
                miss_object: 0.0,
                misclassify: 0.0,
                mark_window: 80f32.to_radians(),
                mark_miss: 0.0,
                mark_false_positive: 0.0,
            },
            nose: NoseModel {
                reach: 0.8,
                accuracy: 1.0,
                undecided: 0.0,
            },
        }
    }
}

impl TrueSensor {
    /// The `paper-noise` profile: a camera that sometimes misses objects
    /// (more often far away), misses marks and misreads shapes, and a nose
    /// that is sometimes wrong or undetermined. Calibrated so that the
    /// paper-faithful engine succeeds on 60%–90% of generated gas-bottle
    /// scenarios (docs/scenarios.md tells how).
    ///
    /// As the paper reports, its failures come from marks the vision system
    /// does not see (15 % of looks at a mark in view), objects it does not
    /// detect (detection falls from 90 % near to 30 % at range, on each
    /// look) and misread shapes (2 %); a mark is imagined on 0.2 % of looks.
    pub fn paper_noise() -> TrueSensor {
        TrueSensor::from_figures(&PAPER_NOISE)
    }

    /// `paper-noise-harsh`, the first calibration of `paper-noise`: as
    /// [`TrueSensor::paper_noise`], but 5 % of objects are never detected
    /// in an episode, wherever they are seen from (so no engine can find
    /// more than about 95 % of the targets), and 1 % of looks see a mark
    /// that is not there.
    pub fn paper_noise_harsh() -> TrueSensor {
        TrueSensor::from_figures(&PAPER_NOISE_HARSH)
    }

    fn from_figures(f: &NoiseFigures) -> TrueSensor {
        let mut m = TrueSensor::perfect();
        m.camera.detect_near = f.detect_near;
        m.camera.detect_far = f.detect_far;
        m.camera.misclassify = f.misclassify;
        m.camera.miss_object = f.miss_object;
        m.camera.mark_miss = f.mark_miss;
        m.camera.mark_false_positive = f.mark_false_positive;
        m.nose.accuracy = f.nose_accuracy;
        m.nose.undecided = f.nose_undecided;
        m
    }

    /// The profile called `name` (one of [`PROFILES`]).
    pub fn profile(name: &str) -> Option<TrueSensor> {
        match name {
            "perfect" => Some(TrueSensor::perfect()),
            "paper-noise" => Some(TrueSensor::paper_noise()),
            "paper-noise-harsh" => Some(TrueSensor::paper_noise_harsh()),
            _ => None,
        }
    }
}

/// The names of the sensor profiles.
pub const PROFILES: &[&str] = &["perfect", "paper-noise", "paper-noise-harsh"];

struct NoiseFigures {
    detect_near: f64,
    detect_far: f64,
    misclassify: f64,
    miss_object: f64,
    mark_miss: f64,
    mark_false_positive: f64,
    nose_accuracy: f64,
    nose_undecided: f64,
}

const PAPER_NOISE: NoiseFigures = NoiseFigures {
    detect_near: 0.9,
    detect_far: 0.3,
    misclassify: 0.02,
    miss_object: 0.0,
    mark_miss: 0.15,
    mark_false_positive: 0.002,
    nose_accuracy: 0.9,
    nose_undecided: 0.1,
};

/// The first calibration of `paper-noise`, kept as `paper-noise-harsh`:
/// 5 % of objects are never detected in an episode and 1 % of looks see a
/// mark that is not there.
const PAPER_NOISE_HARSH: NoiseFigures = NoiseFigures {
    miss_object: 0.05,
    mark_false_positive: 0.01,
    ..PAPER_NOISE
};

/// How close `approach` drives to an object when its cell's neighbours are
/// out of the nose's reach: this fraction of the reach from its edge.
pub(crate) const APPROACH_FRACTION: f32 = 0.9;
