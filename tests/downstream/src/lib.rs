//! The four tasks of issue 17, written as a user of the `somrl` crate writes them: see
//! `tests/tasks.rs`. Nothing here; this crate exists for its tests.
