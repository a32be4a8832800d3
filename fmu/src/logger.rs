//! Messages to the master through its logger callback, with the log
//! categories of the model description.
//!
//! FMI 2.0: messages that explain a Warning, Discard, Error or Fatal status are
//! always sent (a master that gets fmi2Error with no reason is stuck); the debug
//! categories (`logEvents`, `logCalls`) only when switched on by loggingOn at
//! instantiation or by fmi2SetDebugLogging. FMI 3.0 forbids any message while
//! logging is off ("If loggingOn = fmi3False, ... the logMessage callback
//! function is not called by the FMU"): its status messages go out only while a
//! category is on, and a failed instantiation, which has no instance to switch
//! logging on for, always says why.

use std::ffi::CString;

use crate::ffi::{self, fmi2ComponentEnvironment, fmi2Status, CallbackLogger};
use crate::ffi3::{fmi3InstanceEnvironment, LogMessageCallback};

/// The importer's callback, of either standard.
enum Sink {
    /// FMI 2.0's `fmi2CallbackLogger` (printf-style, with the instance's name).
    Fmi2 {
        callback: CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
    },
    /// FMI 3.0's `fmi3LogMessageCallback` (the message as it is).
    Fmi3 {
        callback: LogMessageCallback,
        environment: fmi3InstanceEnvironment,
    },
}

/// Where and how an instance logs.
pub struct Logger {
    sink: Sink,
    categories: &'static [(&'static str, &'static str)],
    enabled: Vec<bool>,
    /// Whether status messages may be sent: always in FMI 2.0; in FMI 3.0
    /// while logging is on.
    may_log: bool,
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
            sink: Sink::Fmi2 {
                callback,
                environment,
                instance_name: c_string(instance_name),
            },
            categories,
            enabled: vec![debug; categories.len()],
            may_log: true,
        }
    }

    /// A logger to an FMI 3.0 importer's callback, as [`Logger::new`]; with
    /// `debug` false it sends nothing until fmi3SetDebugLogging switches a
    /// category on.
    pub fn fmi3(
        callback: LogMessageCallback,
        environment: fmi3InstanceEnvironment,
        categories: &'static [(&'static str, &'static str)],
        debug: bool,
    ) -> Self {
        Self {
            sink: Sink::Fmi3 {
                callback,
                environment,
            },
            categories,
            enabled: vec![debug; categories.len()],
            may_log: debug,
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
        if let Sink::Fmi3 { .. } = self.sink {
            self.may_log = self.enabled.iter().any(|&e| e);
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

    /// A message about a call's status (sent unless OK, and in FMI 3.0 only
    /// while logging is on).
    pub fn status(&self, status: fmi2Status, message: &str) {
        if self.may_log {
            self.refusal(status, message);
        }
    }

    /// A message about a status sent whatever the logging settings: a failed
    /// instantiation's reason.
    pub fn refusal(&self, status: fmi2Status, message: &str) {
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
        let (category, message) = (c_string(category), c_string(message));
        match &self.sink {
            Sink::Fmi2 {
                callback: Some(callback),
                environment,
                instance_name,
            } => {
                // SAFETY: the master gave this callback for this instance;
                // every string is NUL-terminated and outlives the call; the
                // message goes in as the argument of a "%s" format so that a
                // '%' in it is never read as a conversion.
                unsafe {
                    callback(
                        *environment,
                        instance_name.as_ptr(),
                        status,
                        category.as_ptr(),
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            Sink::Fmi3 {
                callback: Some(callback),
                environment,
            } => {
                // SAFETY: as above; FMI 3.0 passes the message as it is.
                unsafe { callback(*environment, status, category.as_ptr(), message.as_ptr()) }
            }
            _ => {}
        }
    }
}

/// `text` as a C string, with any interior NUL replaced.
fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    //! The category filter and the status categories, through a callback
    //! that records what it is sent.

    use super::*;
    use std::cell::RefCell;
    use std::ffi::{c_char, CStr};

    const CATEGORIES: &[(&str, &str)] = &[
        ("logEvents", ""),
        ("logCalls", ""),
        ("logStatusWarning", ""),
        ("logStatusDiscard", ""),
        ("logStatusError", ""),
        ("logStatusFatal", ""),
        ("logAll", ""),
    ];

    thread_local! {
        /// (status, category, message) of every message sent on this thread.
        static SENT: RefCell<Vec<(fmi2Status, String, String)>> = const { RefCell::new(Vec::new()) };
    }

    /// The callback as a six-argument function: the logger always sends
    /// "%s" and one string, which the x86-64 System V and AArch64 ABIs pass
    /// where a sixth pointer parameter is read (as fmu/tests/api/common).
    unsafe extern "C" fn record(
        _env: fmi2ComponentEnvironment,
        _name: ffi::fmi2String,
        status: fmi2Status,
        category: ffi::fmi2String,
        _format: ffi::fmi2String,
        message: *const c_char,
    ) {
        // SAFETY: the logger passes NUL-terminated strings.
        let (category, message) = unsafe {
            (
                CStr::from_ptr(category).to_string_lossy().into_owned(),
                CStr::from_ptr(message).to_string_lossy().into_owned(),
            )
        };
        SENT.with(|s| s.borrow_mut().push((status, category, message)));
    }

    fn logger(debug: bool) -> Logger {
        type Fixed = unsafe extern "C" fn(
            fmi2ComponentEnvironment,
            ffi::fmi2String,
            fmi2Status,
            ffi::fmi2String,
            ffi::fmi2String,
            *const c_char,
        );
        // SAFETY: see `record`.
        let callback: CallbackLogger = Some(unsafe {
            std::mem::transmute::<
                Fixed,
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    ffi::fmi2String,
                    fmi2Status,
                    ffi::fmi2String,
                    ffi::fmi2String,
                    ...
                ),
            >(record)
        });
        SENT.with(|s| s.borrow_mut().clear());
        Logger::new(callback, std::ptr::null_mut(), "test", CATEGORIES, debug)
    }

    fn sent() -> Vec<(fmi2Status, String, String)> {
        SENT.with(|s| s.borrow_mut().drain(..).collect())
    }

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn debug_messages_follow_the_categories_switched_on() {
        let mut l = logger(false);
        l.debug("logEvents", "off");
        assert!(sent().is_empty());
        // One category: that one only.
        l.set_categories(true, &names(&["logEvents"])).unwrap();
        assert!(l.is_on("logEvents") && !l.is_on("logCalls"));
        l.debug("logCalls", "not this");
        l.debug("logEvents", "this");
        assert_eq!(sent(), [(ffi::OK, "logEvents".into(), "this".into())]);
        // No names: every category; logAll likewise; off again by name.
        let mut l = logger(false);
        l.set_categories(true, &[]).unwrap();
        l.debug("logCalls", "all on");
        assert_eq!(sent().len(), 1);
        let mut l = logger(false);
        l.set_categories(true, &names(&["logAll"])).unwrap();
        assert!(l.is_on("logCalls") && l.is_on("logEvents"));
        l.set_categories(false, &names(&["logCalls"])).unwrap();
        assert!(!l.is_on("logCalls") && l.is_on("logEvents"));
        // An unknown name is refused and changes nothing.
        assert_eq!(
            l.set_categories(false, &names(&["logEvents", "nope"])),
            Err("nope".into())
        );
        assert!(l.is_on("logEvents"));
        assert!(!l.is_on("nope"));
        // loggingOn at instantiation: everything.
        let l = logger(true);
        l.debug("logCalls", "debug on");
        assert_eq!(sent().len(), 1);
    }

    /// FMI 3.0's callback: the message as it is (no format), with its
    /// status and category.
    unsafe extern "C" fn record3(
        _env: fmi3InstanceEnvironment,
        status: fmi2Status,
        category: ffi::fmi2String,
        message: ffi::fmi2String,
    ) {
        // SAFETY: the logger passes NUL-terminated strings.
        let (category, message) = unsafe {
            (
                CStr::from_ptr(category).to_string_lossy().into_owned(),
                CStr::from_ptr(message).to_string_lossy().into_owned(),
            )
        };
        SENT.with(|s| s.borrow_mut().push((status, category, message)));
    }

    #[test]
    fn an_fmi3_logger_is_silent_until_logging_is_on_and_sends_the_message_as_it_is() {
        SENT.with(|s| s.borrow_mut().clear());
        let mut l = Logger::fmi3(Some(record3), std::ptr::null_mut(), CATEGORIES, false);
        l.status(ffi::ERROR, "not while logging is off");
        l.debug("logEvents", "off");
        assert!(sent().is_empty());
        l.refusal(ffi::ERROR, "an instantiation's reason");
        l.set_categories(true, &names(&["logEvents"])).unwrap();
        l.status(ffi::ERROR, "100% wrong");
        l.debug("logEvents", "on");
        assert_eq!(
            sent(),
            [
                (
                    ffi::ERROR,
                    "logStatusError".into(),
                    "an instantiation's reason".into()
                ),
                (ffi::ERROR, "logStatusError".into(), "100% wrong".into()),
                (ffi::OK, "logEvents".into(), "on".into())
            ]
        );
        l.set_categories(false, &[]).unwrap();
        l.status(ffi::ERROR, "off again");
        assert!(sent().is_empty());
        // No callback: nothing sent, nothing breaks.
        Logger::fmi3(None, std::ptr::null_mut(), CATEGORIES, true).status(ffi::ERROR, "x");
        assert!(sent().is_empty());
    }

    #[test]
    fn statuses_go_out_in_their_categories_whatever_is_switched_on() {
        let l = logger(false);
        l.status(ffi::OK, "fine");
        assert!(sent().is_empty(), "fmi2OK needs no explanation");
        for (status, category) in [
            (ffi::WARNING, "logStatusWarning"),
            (ffi::DISCARD, "logStatusDiscard"),
            (ffi::ERROR, "logStatusError"),
            (ffi::FATAL, "logStatusFatal"),
        ] {
            l.status(status, "why");
            assert_eq!(sent(), [(status, category.to_string(), "why".to_string())]);
        }
    }
}
