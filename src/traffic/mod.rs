//! Target-lane traffic: the initial queue (positions, gaps and each car's IDM
//! headway), pure and seeded.

pub mod queue;
