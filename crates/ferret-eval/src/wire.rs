//! The JSON wire format of an instance, kept separate from the validated
//! [`Instance`](crate::Instance): these types accept anything of the right
//! shape; [`Instance::from_wire`](crate::Instance::from_wire) checks it.
//!
//! The `tests` object keeps the order in which its keys are written (it
//! is read into a `Vec`, not a map), because declaration order breaks ties.

use std::fmt;

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A point in the plane, `[x, y]`.
pub type Point = [f64; 2];

/// A whole instance as written in JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstanceJson {
    /// Where the robot starts; without it (and without `distances`),
    /// travel is not counted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<Point>,
    /// Travel costs between the start and the tests' sites, instead of
    /// coordinates (`start` and `at`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distances: Option<DistancesJson>,
    /// The tests, in declaration order.
    pub tests: TestsJson,
    /// The candidates, in declaration order.
    pub candidates: Vec<CandidateJson>,
}

/// Travel costs given as a matrix, e.g. path lengths in a house with walls:
/// row and column 0 are the start, row and column `k` the site of test
/// `sites[k - 1]`; `matrix[a][b]` is the cost of driving from a to b.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistancesJson {
    /// The tests performed at a site of their own (the others are
    /// performed from anywhere and do not move the robot), in the matrix's
    /// order after the start.
    pub sites: Vec<String>,
    /// `(sites + 1) × (sites + 1)` costs, each in [0, 10^12], 0 on the
    /// diagonal; neither symmetry nor the triangle inequality is required.
    pub matrix: Vec<Vec<f64>>,
}

/// The `tests` object: name → test, in the order written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TestsJson(pub Vec<(String, TestJson)>);

/// One test: the probability that it comes out true, its cost, and where
/// the robot must be to perform it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TestJson {
    /// Probability that the test's true value is 1.
    pub p: f64,
    /// The cost of performing it (travel excluded).
    pub cost: f64,
    /// Where it is performed; a test without `at` does not move the robot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<Point>,
}

/// One candidate: a name and its feature tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CandidateJson {
    /// The candidate's name.
    pub name: String,
    /// Its feature tree; the candidate matches when it evaluates to 1.
    pub feature: FeatureJson,
}

impl CandidateJson {
    /// Candidates `K1`, `K2`, ... with these features, in order: how
    /// generated instances name their candidates.
    pub fn numbered(features: Vec<FeatureJson>) -> Vec<CandidateJson> {
        features
            .into_iter()
            .enumerate()
            .map(|(k, feature)| CandidateJson {
                name: format!("K{}", k + 1),
                feature,
            })
            .collect()
    }
}

/// A feature node: `{"test": name}`, `{"and": [...]}` or `{"or": [...]}`:
/// exactly one key (read by hand, so that `{"and": ..., "or": ...}` or
/// `{}` is refused saying so, not as "expected value").
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FeatureJson {
    /// A simple feature: one test.
    Test(String),
    /// Holds when every child holds.
    And(Vec<FeatureJson>),
    /// Holds when some child holds.
    Or(Vec<FeatureJson>),
}

impl FeatureJson {
    /// `{"test": name}`.
    pub fn test(name: impl Into<String>) -> FeatureJson {
        FeatureJson::Test(name.into())
    }
}

/// The keys a feature node may have, one of them.
const FEATURE_KEYS: &[&str] = &["test", "and", "or"];

impl<'de> Deserialize<'de> for FeatureJson {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<FeatureJson, D::Error> {
        struct Node;
        impl<'de> Visitor<'de> for Node {
            type Value = FeatureJson;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(
                    "a feature node: {\"test\": NAME}, {\"and\": [node, ...]} or {\"or\": [node, ...]}",
                )
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<FeatureJson, A::Error> {
                use serde::de::Error;
                let Some(key) = map.next_key::<String>()? else {
                    return Err(A::Error::custom(
                        "an empty feature node: it needs one key, `test`, `and` or `or`",
                    ));
                };
                let node = match key.as_str() {
                    "test" => FeatureJson::Test(map.next_value()?),
                    "and" => FeatureJson::And(map.next_value()?),
                    "or" => FeatureJson::Or(map.next_value()?),
                    other => return Err(A::Error::unknown_field(other, FEATURE_KEYS)),
                };
                if let Some(second) = map.next_key::<String>()? {
                    return Err(A::Error::custom(format!(
                        "a feature node has both `{key}` and `{second}`: a node is one of {{\"test\": NAME}}, {{\"and\": [...]}}, {{\"or\": [...]}}; nest them to combine"
                    )));
                }
                Ok(node)
            }
        }
        deserializer.deserialize_map(Node)
    }
}

impl Serialize for TestsJson {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (name, test) in &self.0 {
            map.serialize_entry(name, test)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for TestsJson {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<TestsJson, D::Error> {
        struct OrderedTests;
        impl<'de> Visitor<'de> for OrderedTests {
            type Value = TestsJson;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object mapping test names to {\"p\", \"cost\", \"at\"?}")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<TestsJson, A::Error> {
                let mut tests = Vec::with_capacity(map.size_hint().unwrap_or(0));
                while let Some((name, test)) = map.next_entry::<String, TestJson>()? {
                    tests.push((name, test));
                }
                Ok(TestsJson(tests))
            }
        }
        deserializer.deserialize_map(OrderedTests)
    }
}
