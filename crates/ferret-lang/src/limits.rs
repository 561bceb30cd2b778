//! The limits of the language: past them a domain is refused when it is
//! checked (or read), with the limit named, instead of making the engine
//! overflow its stack, allocate without bound or search for minutes.

/// How many levels a query may nest once the complex features it uses are
/// expanded: each `and` / `or`, each generator and each use of a complex
/// feature is one level. The engine instantiates and evaluates queries
/// recursively and counts generated locations to this depth, so a deeper
/// query is refused (a chain of 33 complex features of one `and` each nests
/// 65 levels).
pub const MAX_NESTING: u32 = 64;

/// The most observation locations one generator may give per object
/// (`locations(?x, N)`). The engine places every location of every
/// perceived object and checks each, so N is a count of robot work: 1 000
/// is far beyond any useful search, and small enough that placing them
/// costs nothing.
pub const MAX_LOCATIONS: u32 = 1_000;

/// The most nodes one candidate's feature tree may have once the query's
/// complex features and generators are expanded (each atom, `and` / `or`
/// and generator is a node; a generator of N locations copies its body N
/// times). The engine instantiates this tree for every perceived object,
/// so a query doubling a feature at each of 30 levels, or two nested
/// generators of 1 000 locations, is refused instead of filling memory:
/// 10 000 nodes is far beyond any search a robot can carry out (the paper's
/// queries have fewer than 20).
pub const MAX_TREE_NODES: u64 = 10_000;

/// The largest cost of one robot action (`cost ACTION = C;`): 10¹², so
/// that the sum of the costs of any search stays a finite number.
pub const MAX_ACTION_COST: f64 = 1e12;

/// The most where-priors (`prior in-sector(?x, SECTOR) ...;`) a domain
/// may declare: the engine weighs each perceived sector at every
/// exploration, and a house has tens of rooms, not thousands.
pub const MAX_WHERE_PRIORS: usize = 1_000;

/// The most cases one conditional prior's table may have: the product of
/// the value counts of the facts it is conditioned on. The checker fills
/// the whole table, so conditioning on several large features at once is
/// refused instead of allocating without bound.
pub const MAX_PRIOR_CASES: usize = 100_000;

/// The most values a simple feature may declare.
pub const MAX_VALUES: usize = 10_000;

/// The longest identifier (feature, template, value or variable name), in
/// bytes. Suggestions for a misspelled name compare it with every known
/// name, so its length bounds that work.
pub const MAX_IDENTIFIER_BYTES: usize = 256;

/// The largest domain file [`crate::read_source`] reads, in bytes (1 MiB;
/// the paper's domain is under 10 KiB).
pub const MAX_SOURCE_BYTES: u64 = 1 << 20;

/// The most diagnostics one parse or check reports; past it the list ends
/// with one more, of kind `limit`, saying how many were left out. Each
/// diagnostic is rendered against the whole source, so without a bound a
/// 1 MiB file of garbage (100 000 syntax errors) took half an hour to show
/// (found by the `domain` fuzz target, docs/reliability.md); the first 100
/// are what a person reads anyway.
pub const MAX_DIAGNOSTICS: usize = 100;
