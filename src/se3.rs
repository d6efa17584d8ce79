//! Twists and rigid transforms (SE(3)).
