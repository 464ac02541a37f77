//! The Imprinter (paper sections 3 and 6-7): boxes around washer holes, sized, turned and
//! placed without conflicts, holes clocked to their boxes, and the virtual faces that
//! result.

pub mod obstacles;
pub mod place;
pub mod sizing;
pub mod topology;
