//! Runs the stages in order and times them.
