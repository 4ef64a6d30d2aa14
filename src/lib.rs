//! mrtrain facade.
