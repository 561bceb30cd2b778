//! The `rollout` strategy: an h-step exact lookahead. (in progress)
