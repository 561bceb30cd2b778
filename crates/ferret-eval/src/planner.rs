//! The `planner` strategy: the conditional-planning competitor. (in progress)
