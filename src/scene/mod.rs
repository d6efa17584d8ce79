//! What an animation is: parameters -> a sequence of frame states and a manifest.
