//! The four tasks of issue 17, as a user writes them against `somrl` alone, with their results
//! asserted, one file each. Each task returns `somrl::Result`: `?` works across the crates.

mod task1;
mod task2;
mod task3;
mod task4;
