//! The per-thread slot where a plugin stage whose trait method cannot return an error
//! (`ErosionModel::update`, whose signature stays as it is) leaves the error for the solver.
//!
//! The adapter runs on the thread that called it and the solver takes the fault right after
//! the call on that same thread, so two simulations on two threads never see each other's.

use crate::error::Error;
use std::cell::RefCell;

thread_local! {
    static FAULT: RefCell<Option<Error>> = const { RefCell::new(None) };
}

/// Leaves `e` for [`take_stage_fault`] (the first one stays if several come before it).
pub(crate) fn raise(e: Error) {
    FAULT.with(|f| {
        f.borrow_mut().get_or_insert(e);
    });
}

/// The error a plugin stage left on this thread since the last call, if any: a solver calls
/// it right after a stage call that cannot return one, and stops with it.
pub fn take_stage_fault() -> Option<Error> {
    FAULT.with(|f| f.borrow_mut().take())
}
