//! The instance→engine bridge: engine strategies evaluated exactly on abstract instances. (in progress)
