//! Logging through the host's `fmi2CallbackLogger`.
//!
//! Policy (documented for users in the README):
//! * `Error` and `Fatal` messages always reach the host: they say why a call
//!   failed, which the standard requires.
//! * With logging off (`loggingOn = fmi2False` at instantiation, or
//!   `fmi2SetDebugLogging(c, fmi2False, 0, NULL)`), only `Warning`, `Error`
//!   and `Fatal` messages are delivered.
//! * `fmi2SetDebugLogging(c, fmi2True, 0, NULL)` enables every category;
//!   with categories, only messages of the listed categories (plus errors)
//!   are delivered; `fmi2SetDebugLogging(c, fmi2False, n, categories)`
//!   turns the listed categories off and leaves the others as they are.

use crate::types::{LoggerFn, Status};
use std::ffi::{c_void, CString};

/// The host's logger of one instance and its category switches.
pub struct Logger {
    callback: Option<LoggerFn>,
    environment: *mut c_void,
    instance_name: CString,
    categories: &'static [&'static str],
    enabled: Vec<bool>,
    /// Whether messages of the category `logCalls` reach the host (kept
    /// with `enabled`: the layer asks on every call).
    calls: bool,
}

// SAFETY: the environment pointer is only handed back to the host's callback;
// FMI 2.0 lets a host call one instance from one thread at a time, and the
// logger is only used from inside calls to its instance.
unsafe impl Send for Logger {}

impl Logger {
    pub(crate) fn new(
        callback: Option<LoggerFn>,
        environment: *mut c_void,
        instance_name: &str,
        categories: &'static [&'static str],
        logging_on: bool,
    ) -> Self {
        let mut l = Logger {
            callback,
            environment,
            instance_name: to_cstring(instance_name),
            categories,
            enabled: vec![false; categories.len()],
            calls: false,
        };
        l.set_all(logging_on);
        l
    }

    /// A logger that prints nothing (for tests and tools).
    pub fn silent() -> Self {
        Logger::new(None, std::ptr::null_mut(), "", &[], false)
    }

    fn set_all(&mut self, on: bool) {
        for (e, c) in self.enabled.iter_mut().zip(self.categories) {
            *e = on || *c == "logStatusWarning";
        }
        self.calls = self.enabled(Status::Ok, "logCalls");
    }

    /// True when messages of the category `logCalls` reach the host.
    pub(crate) fn calls_enabled(&self) -> bool {
        self.calls
    }

    /// `fmi2SetDebugLogging`; `Err` names an undeclared category.
    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[String],
    ) -> Result<(), String> {
        if let Some(bad) = categories
            .iter()
            .find(|c| !self.categories.contains(&c.as_str()))
        {
            return Err(format!(
                "unknown log category `{bad}`; declared: {}",
                self.categories.join(", ")
            ));
        }
        if categories.is_empty() {
            self.set_all(on);
        } else if on {
            for (e, c) in self.enabled.iter_mut().zip(self.categories) {
                *e = categories.iter().any(|x| x == c);
            }
        } else {
            for (e, c) in self.enabled.iter_mut().zip(self.categories) {
                if categories.iter().any(|x| x == c) {
                    *e = false;
                }
            }
        }
        self.calls = self.enabled(Status::Ok, "logCalls");
        Ok(())
    }

    /// True when a message of this status and category reaches the host.
    pub fn enabled(&self, status: Status, category: &str) -> bool {
        if self.callback.is_none() {
            return false;
        }
        if matches!(status, Status::Error | Status::Fatal) {
            return true;
        }
        self.categories
            .iter()
            .position(|c| *c == category)
            .is_some_and(|i| self.enabled[i])
    }

    /// Sends one message; the message is passed as the argument of a `"%s"`
    /// format, so `%` in it is never interpreted.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        if !self.enabled(status, category) {
            return;
        }
        let Some(cb) = self.callback else { return };
        let category = to_cstring(category);
        let message = to_cstring(message);
        // SAFETY: the callback is the host's logger, given at instantiation;
        // every pointer is a valid NUL-terminated string that outlives the
        // call, and the format "%s" consumes exactly one string argument.
        unsafe {
            cb(
                self.environment,
                self.instance_name.as_ptr(),
                status as i32,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Status::Error, "logStatusError", message);
    }
}

/// A C string from any text (interior NULs become U+FFFD).
pub(crate) fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).unwrap_or_default()
}
