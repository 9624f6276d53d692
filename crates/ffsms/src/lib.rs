//! The planar free-floating space manipulator model.
