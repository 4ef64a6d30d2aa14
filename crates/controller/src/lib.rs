//! Semi-active control laws for MR dampers (placeholder until the controller issue lands).
#![cfg_attr(not(any(feature = "std", test)), no_std)]
