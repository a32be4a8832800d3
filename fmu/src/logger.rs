//! Messages to the master through its logger callback, with the log
//! categories of the model description.
//!
//! Messages that explain a Warning, Discard, Error or Fatal status are always
//! sent (a master that gets fmi2Error with no reason is stuck); the debug
//! categories (`logEvents`, `logCalls`) only when switched on by loggingOn at
//! instantiation or by fmi2SetDebugLogging.

use std::ffi::CString;

use crate::ffi::{self, fmi2ComponentEnvironment, fmi2Status, CallbackLogger};

/// Where and how an instance logs.
pub struct Logger {
    callback: CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    categories: &'static [(&'static str, &'static str)],
    enabled: Vec<bool>,
}

// SAFETY: the callback and environment belong to the master, which the FMI
// standard makes responsible for calling an instance from one thread at a
// time; the logger is only used from within calls on its instance.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger for `instance_name` with the model's log `categories`;
    /// `debug` switches every category on.
    pub fn new(
        callback: CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        categories: &'static [(&'static str, &'static str)],
        debug: bool,
    ) -> Self {
        Self {
            callback,
            environment,
            instance_name: c_string(instance_name),
            categories,
            enabled: vec![debug; categories.len()],
        }
    }

    /// Switches the named categories (all when `names` is empty) on or off;
    /// an unknown name changes nothing and is returned.
    pub fn set_categories(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        let mut index = Vec::with_capacity(names.len());
        for name in names {
            match self.categories.iter().position(|(n, _)| n == name) {
                Some(i) => index.push(i),
                None => return Err(name.clone()),
            }
        }
        if names.is_empty() || names.iter().any(|n| n == "logAll") {
            self.enabled.iter_mut().for_each(|e| *e = on);
        } else {
            index.into_iter().for_each(|i| self.enabled[i] = on);
        }
        Ok(())
    }

    /// Whether a debug category is on.
    pub fn is_on(&self, category: &str) -> bool {
        self.categories
            .iter()
            .position(|(n, _)| *n == category)
            .is_some_and(|i| self.enabled[i])
    }

    /// A message about a call's status (always sent unless OK).
    pub fn status(&self, status: fmi2Status, message: &str) {
        let category = match status {
            ffi::OK => return,
            ffi::WARNING => "logStatusWarning",
            ffi::DISCARD => "logStatusDiscard",
            ffi::FATAL => "logStatusFatal",
            _ => "logStatusError",
        };
        self.send(status, category, message);
    }

    /// A debug message in `category`, sent only when that category is on.
    /// (Called on every FMI call for `logCalls`: with everything off, the
    /// usual case, it returns before comparing any names.)
    pub fn debug(&self, category: &str, message: &str) {
        if self.enabled.iter().any(|&on| on) && self.is_on(category) {
            self.send(ffi::OK, category, message);
        }
    }

    fn send(&self, status: fmi2Status, category: &str, message: &str) {
        if let Some(callback) = self.callback {
            let (category, message) = (c_string(category), c_string(message));
            // SAFETY: the master gave this callback for this instance; every
            // string is NUL-terminated and outlives the call; the message goes
            // in as the argument of a "%s" format so that a '%' in it is never
            // read as a conversion.
            unsafe {
                callback(
                    self.environment,
                    self.instance_name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    message.as_ptr(),
                );
            }
        }
    }
}

/// `text` as a C string, with any interior NUL replaced.
fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}
