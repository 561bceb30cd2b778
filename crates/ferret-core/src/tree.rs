//! A candidate's instantiated feature tree, with truth, probability and
//! "still checkable" kept up to date incrementally.
//!
//! The root is the conjunction of the query's features; its children are the
//! paper's `sat(c) ∪ undec(c)` (children with truth 1 are `sat`, those with u
//! are `undec`). Leaves are simple feature instances, each reading one
//! interned [`crate::belief::Fact`].

use ferret_lang::Domain;
use ferret_lang::model::{Expr, FeatureId, FeatureKind, Generator, Junction, Query, Term};

use crate::belief::{ArgKey, BeliefState, FactKey, LeafRef};
use crate::config::{CheckMode, EngineConfig};
use crate::truth::{Truth, growing_junction_truth, junction_truth};

mod grow;
mod joint;
mod reopen;

pub(crate) use joint::Inference;

/// Marks the root's missing parent.
pub(crate) const NO_PARENT: u32 = u32::MAX;

/// One node of a candidate's tree.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub kind: NodeKind,
    pub parent: u32,
    /// Human-readable name, e.g. `marked(gb-1)` or `shape(cup-1) = cup`.
    pub label: String,
    pub truth: Truth,
    /// P(node holds): Eq. (1) at the root, Eq. (2) at junctions, the
    /// posterior (the prior before any reading) at undecided leaves, 1 or 0
    /// at decided ones.
    pub p: f64,
    /// Undecided leaves under undecided nodes that may still be checked.
    pub open: u32,
    /// A leaf re-opened (by recovery or to verify an answer) when its fact
    /// had this many decided readings: it stays undecided, whatever its
    /// posterior, until one more reading or until it can no longer be
    /// checked; then the thresholds decide it again.
    pub reopened: Option<usize>,
    /// Whether this is an `objects(CLASS)` generator's junction, which
    /// grows as objects are perceived: while it may still grow, its `or`
    /// is never 0 and its `and` never 1 (they stay u).
    pub grows: bool,
}

/// What a node is.
#[derive(Clone, Debug)]
pub(crate) enum NodeKind {
    /// A simple feature instance that must take value `wanted` (its prior
    /// may be conditioned on other facts: see [`crate::belief::Fact::parent`]).
    Leaf { fact: u32, wanted: u32 },
    /// An `and` / `or` of the children (node indices).
    Junction(Junction, Vec<u32>),
}

/// A candidate's tree; node 0 is the root.
#[derive(Clone, Debug)]
pub(crate) struct Tree {
    pub nodes: Vec<Node>,
    /// The `objects(CLASS)` generators of the tree, each with what it needs
    /// to add the instance of a newly perceived object ([`Tree::grow`]).
    pub watches: Vec<Watch>,
    /// How the node probabilities are computed: Eq. (2) with independent
    /// leaves, or exactly over the facts its leaves share, for the root and
    /// every node above a shared leaf (under [`crate::CheckMode::Bayes`]
    /// only; see [`joint`]).
    pub inference: Inference,
}

/// An `objects(CLASS)` generator of a tree: its junction node and what an
/// instance for a new object is built from (`tree/grow.rs` builds it).
#[derive(Clone, Debug)]
pub(crate) struct Watch {
    /// The generator's junction node.
    pub node: u32,
    /// The class gone through; `None` for every class.
    pub class: Option<String>,
    /// The objects bound where the generator stands, which it leaves out.
    bound: Vec<u32>,
    /// The bindings where the generator stands.
    env: Vec<(String, Bound)>,
    /// The generated variable.
    var: String,
    /// The body, instantiated once per object.
    body: Expr,
}

/// A variable binding during instantiation.
#[derive(Clone, Debug)]
enum Bound {
    Arg(ArgKey),
    /// A value symbol (a query atom's value bound to a complex feature's value parameter).
    Value(String),
}

struct Builder<'a> {
    domain: &'a Domain,
    belief: &'a mut BeliefState,
    candidate: u32,
    nodes: Vec<Node>,
    /// The objects generators instantiated so far.
    watches: Vec<Watch>,
}

impl Tree {
    /// Instantiates `query` for object `object`, registering every leaf with
    /// its fact (and every conditioned prior with the fact it depends on),
    /// and evaluates the tree once. Returns the tree and the number of node
    /// evaluations performed.
    pub fn instantiate(
        domain: &Domain,
        config: &EngineConfig,
        query: &Query,
        belief: &mut BeliefState,
        object: u32,
        candidate: u32,
    ) -> (Tree, u64) {
        let mut b = Builder {
            domain,
            belief,
            candidate,
            nodes: Vec::new(),
            watches: Vec::new(),
        };
        let name = b.belief.objects[object as usize].name;
        let env = vec![(query.var().to_string(), Bound::Arg(ArgKey::Name(name)))];
        // Place the observation locations once, for the largest generator.
        let most = max_locations(domain, query.body(), 0);
        if most > 0 {
            b.belief.ensure_viewpoints(object, most);
        }
        let label = format!("query({})", b.belief.objects[object as usize].id);
        let root = b.push(label, NO_PARENT);
        // The query's features are the items of a top-level `and`.
        let top: Vec<&Expr> = match &query.body() {
            Expr::Junction(Junction::And, items) => items.iter().collect(),
            other => vec![other],
        };
        let children = top.iter().map(|e| b.expr(e, &env, root)).collect();
        b.nodes[root as usize].kind = NodeKind::Junction(Junction::And, children);
        let mut tree = Tree {
            nodes: b.nodes,
            watches: b.watches,
            inference: Inference::Independent,
        };
        if config.check_mode == CheckMode::Bayes && config.exact_probabilities {
            tree.inference = Inference::of(&tree, domain, belief);
        }
        // Parents precede children, so the reverse order evaluates bottom-up.
        let mut evaluations = 0;
        for n in (0..tree.nodes.len()).rev() {
            tree.eval(domain, config, belief, n as u32);
            evaluations += 1;
        }
        (tree, evaluations)
    }

    /// Re-evaluates node `n` and its ancestors after a change below or at
    /// `n`; returns the number of node evaluations.
    pub fn propagate(
        &mut self,
        domain: &Domain,
        config: &EngineConfig,
        belief: &BeliefState,
        mut n: u32,
    ) -> u64 {
        let mut evaluations = 0;
        while n != NO_PARENT {
            self.eval(domain, config, belief, n);
            evaluations += 1;
            n = self.nodes[n as usize].parent;
        }
        evaluations
    }

    /// Evaluates node `n` from its fact or its children.
    fn eval(&mut self, domain: &Domain, config: &EngineConfig, belief: &BeliefState, n: u32) {
        let (truth, p, open) = match &self.nodes[n as usize].kind {
            NodeKind::Leaf { fact, wanted } => {
                let readings = belief.readings(*fact);
                let open = u32::from(
                    belief.facts[*fact as usize].tries < config.max_undecided
                        && readings < config.max_readings as usize,
                );
                let held = open == 1
                    && self.nodes[n as usize]
                        .reopened
                        .is_some_and(|r| readings <= r);
                if readings == 0 {
                    let p = belief.prior(domain, *fact, *wanted);
                    (Truth::Undecided, p, open)
                } else if held {
                    let q = belief.posterior(domain, *fact, *wanted);
                    (Truth::Undecided, q, open)
                } else {
                    // Decided at a threshold; perfect readings give exactly 1 or 0.
                    let q = belief.posterior(domain, *fact, *wanted);
                    if q >= config.accept {
                        (Truth::True, 1.0, 0)
                    } else if q <= config.reject {
                        (Truth::False, 0.0, 0)
                    } else {
                        (Truth::Undecided, q, open)
                    }
                }
            }
            NodeKind::Junction(j, children) => {
                let kids = children.iter().map(|&c| &self.nodes[c as usize]);
                let truth = junction_truth(*j, kids.clone().map(|k| k.truth));
                let truth = if self.nodes[n as usize].grows {
                    growing_junction_truth(*j, truth)
                } else {
                    truth
                };
                let p = match j {
                    Junction::And => kids.clone().map(|k| k.p).product(),
                    Junction::Or => 1.0 - kids.clone().map(|k| 1.0 - k.p).product::<f64>(),
                };
                // An AND with an undecided child that can no longer be
                // checked can never hold: checking its siblings is futile.
                let stuck = *j == Junction::And
                    && kids
                        .clone()
                        .any(|k| k.truth == Truth::Undecided && k.open == 0);
                let open = if truth.is_decided() || stuck {
                    0
                } else {
                    kids.map(|k| k.open).sum()
                };
                (truth, p, open)
            }
        };
        let node = &mut self.nodes[n as usize];
        node.truth = truth;
        node.p = p;
        node.open = open;
        // The root of a tree whose leaves share facts: it and every node
        // above a shared leaf, exactly, over the joint of those facts
        // (evaluation ends at the root, so every node is current here).
        if n == 0
            && let Inference::Joint(joint) = &self.inference
            && let Some(marginals) = joint.marginals(self, domain, belief, true)
        {
            for (k, (node, m)) in self.nodes.iter_mut().zip(marginals).enumerate() {
                if node.truth == Truth::Undecided && joint.touches(k) {
                    node.p = m;
                }
            }
        }
    }

    /// Whether the candidate has an open leaf and every open leaf has at
    /// least one decided reading.
    pub fn all_open_leaves_read(&self, belief: &BeliefState) -> bool {
        let mut stack = vec![0u32];
        let mut any = false;
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n as usize];
            if node.open == 0 {
                continue;
            }
            match &node.kind {
                NodeKind::Leaf { fact, .. } => {
                    if belief.readings(*fact) == 0 {
                        return false;
                    }
                    any = true;
                }
                NodeKind::Junction(_, children) => stack.extend(children),
            }
        }
        any
    }

    /// Whether any leaf's fact was read by an imperfect sensor.
    pub fn has_soft_reading(&self, belief: &BeliefState) -> bool {
        self.nodes.iter().any(|n| match &n.kind {
            NodeKind::Leaf { fact, .. } => belief.facts[*fact as usize]
                .evidence
                .as_ref()
                .is_some_and(|e| e.soft),
            NodeKind::Junction(..) => false,
        })
    }

    /// The root: the candidate as a whole.
    pub fn root(&self) -> &Node {
        &self.nodes[0]
    }

    /// P(the candidate is a complete match) with every leaf at its
    /// posterior, decided or not (Eq. 2 with independent leaves, exact over
    /// the shared facts under [`Inference::Joint`]): how sure an answer is, as
    /// opposed to the node probabilities, which take a decided leaf as
    /// certain.
    pub fn match_probability(&self, domain: &Domain, belief: &BeliefState) -> f64 {
        let eq2 = || self.probability(0, domain, belief);
        match &self.inference {
            Inference::Joint(joint) => joint
                .probability(self, domain, belief, false)
                .unwrap_or_else(eq2),
            _ => eq2(),
        }
    }

    /// Eq. (2) at node `n` with every leaf at its posterior.
    pub(crate) fn probability(&self, n: u32, domain: &Domain, belief: &BeliefState) -> f64 {
        match &self.nodes[n as usize].kind {
            NodeKind::Leaf { fact, wanted } => belief.posterior(domain, *fact, *wanted),
            NodeKind::Junction(Junction::And, c) => c
                .iter()
                .map(|&k| self.probability(k, domain, belief))
                .product(),
            NodeKind::Junction(Junction::Or, c) => {
                1.0 - c
                    .iter()
                    .map(|&k| 1.0 - self.probability(k, domain, belief))
                    .product::<f64>()
            }
        }
    }

    /// The children of node `n` (none for a leaf).
    pub fn children(&self, n: u32) -> &[u32] {
        match &self.nodes[n as usize].kind {
            NodeKind::Leaf { .. } => &[],
            NodeKind::Junction(_, c) => c,
        }
    }
}

impl Builder<'_> {
    fn push(&mut self, label: String, parent: u32) -> u32 {
        self.nodes.push(Node {
            kind: NodeKind::Junction(Junction::And, Vec::new()),
            parent,
            label,
            truth: Truth::Undecided,
            p: 1.0,
            open: 0,
            reopened: None,
            grows: false,
        });
        (self.nodes.len() - 1) as u32
    }

    fn expr(&mut self, e: &Expr, env: &[(String, Bound)], parent: u32) -> u32 {
        match e {
            Expr::Atom(atom) => {
                let args: Vec<ArgKey> = atom.args().iter().map(|t| self.arg(t, env)).collect();
                let value = match &atom.value() {
                    Term::Var(v) => match lookup(env, v) {
                        Bound::Value(s) => s.clone(),
                        Bound::Arg(a) => self.belief.arg_name(a),
                    },
                    Term::Symbol(s) => s.clone(),
                    Term::Number(x) => x.to_string(),
                };
                let feature = self.domain.feature(atom.feature());
                let call = self.call_label(feature.name(), &args);
                match &feature.kind() {
                    FeatureKind::Simple(s) => {
                        let label = if s.boolean() && value == "true" {
                            call
                        } else {
                            format!("{call} = {value}")
                        };
                        let n = self.push(label, parent);
                        self.leaf(n, atom.feature(), args, s.value_index(&value));
                        n
                    }
                    FeatureKind::Complex(c) => {
                        let label = if c.value_param().is_some() {
                            format!("{call} = {value}")
                        } else {
                            call
                        };
                        let mut inner: Vec<(String, Bound)> = feature
                            .params()
                            .iter()
                            .zip(args)
                            .map(|(p, a)| (p.name().to_string(), Bound::Arg(a)))
                            .collect();
                        if let Some(v) = &c.value_param() {
                            inner.push((v.to_string(), Bound::Value(value)));
                        }
                        let n = self.expr(c.body(), &inner, parent);
                        // The complex feature names its defining node.
                        self.nodes[n as usize].label = label;
                        n
                    }
                }
            }
            Expr::Junction(j, items) => {
                let n = self.push(String::new(), parent);
                let children: Vec<u32> = items.iter().map(|i| self.expr(i, env, n)).collect();
                self.nodes[n as usize].label = self.junction_label(*j, &children);
                self.nodes[n as usize].kind = NodeKind::Junction(*j, children);
                n
            }
            Expr::Each(each) => {
                let (around, count) = match each.generator() {
                    Generator::Locations { around, count } => (around, count),
                    Generator::Objects { class } => {
                        return self.objects(each, class.as_deref(), env, parent);
                    }
                };
                let n = self.push(String::new(), parent);
                let around = match lookup(env, around) {
                    Bound::Arg(a) => self.belief.arg_object(a),
                    Bound::Value(_) => None,
                };
                // Locations exist only around objects; the engine's query
                // check refuses generators around anything else.
                let children: Vec<u32> = match around {
                    Some(o) => {
                        let have = self.belief.ensure_viewpoints(o, *count);
                        (0..have)
                            .map(|k| {
                                let mut inner = env.to_vec();
                                let location = ArgKey::Location {
                                    object: o,
                                    index: k,
                                };
                                inner.push((each.var().to_string(), Bound::Arg(location)));
                                self.expr(each.body(), &inner, n)
                            })
                            .collect()
                    }
                    None => Vec::new(),
                };
                self.nodes[n as usize].label = self.junction_label(each.junction(), &children);
                self.nodes[n as usize].kind = NodeKind::Junction(each.junction(), children);
                n
            }
        }
    }

    /// Makes node `n` a leaf reading fact `feature(args)`. A value the
    /// feature cannot take makes a leaf that can never hold.
    fn leaf(&mut self, n: u32, feature: FeatureId, args: Vec<ArgKey>, wanted: Option<usize>) {
        let Some(wanted) = wanted else {
            // Why: the checker rejects unknown symbol values; a value bound at
            // run time that the feature lacks simply never matches: an empty
            // `or` is 0.
            self.nodes[n as usize].kind = NodeKind::Junction(Junction::Or, Vec::new());
            return;
        };
        let fact = self.belief.intern(FactKey { feature, args });
        let at = LeafRef {
            candidate: self.candidate,
            node: n,
        };
        self.belief.facts[fact as usize].leaves.push(at);
        // A reading of any fact up the chain of conditioning facts changes
        // this leaf's prior.
        for on in self.belief.link(self.domain, fact) {
            self.belief.facts[on as usize].dependents.push(at);
        }
        self.nodes[n as usize].kind = NodeKind::Leaf {
            fact,
            wanted: wanted as u32,
        };
    }

    fn arg(&mut self, t: &Term, env: &[(String, Bound)]) -> ArgKey {
        match t {
            Term::Var(v) => match lookup(env, v) {
                Bound::Arg(a) => a.clone(),
                Bound::Value(s) => ArgKey::Name(self.belief.name(s)),
            },
            Term::Symbol(s) => ArgKey::Name(self.belief.name(s)),
            Term::Number(x) => ArgKey::Name(self.belief.name(&x.to_string())),
        }
    }

    fn call_label(&self, name: &str, args: &[ArgKey]) -> String {
        let args: Vec<String> = args.iter().map(|a| self.belief.arg_name(a)).collect();
        format!("{name}({})", args.join(", "))
    }

    fn junction_label(&self, j: Junction, children: &[u32]) -> String {
        let op = match j {
            Junction::And => "and",
            Junction::Or => "or",
        };
        let items: Vec<&str> = children
            .iter()
            .map(|&c| self.nodes[c as usize].label.as_str())
            .collect();
        format!("({op} {})", items.join(", "))
    }
}

/// The largest `locations(?x, N)` count in `e`, through complex features.
fn max_locations(domain: &Domain, e: &Expr, depth: u32) -> u32 {
    // The checker refuses recursive features and bounds the nesting; the
    // bound keeps this walk total whatever it is given.
    if depth > ferret_lang::MAX_NESTING {
        return 0;
    }
    match e {
        Expr::Atom(a) => match &domain.features().get(a.feature().index()).map(|f| f.kind()) {
            Some(FeatureKind::Complex(c)) => max_locations(domain, c.body(), depth + 1),
            _ => 0,
        },
        Expr::Junction(_, items) => items
            .iter()
            .map(|i| max_locations(domain, i, depth + 1))
            .max()
            .unwrap_or(0),
        Expr::Each(each) => {
            let count = match each.generator() {
                Generator::Locations { count, .. } => *count,
                Generator::Objects { .. } => 0,
            };
            count.max(max_locations(domain, each.body(), depth + 1))
        }
    }
}

fn lookup<'e>(env: &'e [(String, Bound)], var: &str) -> &'e Bound {
    env.iter()
        .rev()
        .find(|(name, _)| name == var)
        .map(|(_, b)| b)
        // The checker guarantees every variable is bound.
        .expect("ferret-lang checked that every variable is bound")
}
