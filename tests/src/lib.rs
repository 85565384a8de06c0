//! Process-level tests that start the real binaries
