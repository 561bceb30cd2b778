//! The evaluation harness behind `ferret eval`. (in progress)
