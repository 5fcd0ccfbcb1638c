//! Python mirrors of the core's enums, with IPC Toolkit's member names.

/// Defines a Python enum mirroring a core enum variant for variant, with `.name` and the
/// class attribute `ALL` (every member but `AUTO`).
macro_rules! mirror_enum {
    ($py:ident, $name:literal, $core:ty, [$($variant:ident),+] $(, $auto:ident)?) => {
        #[doc = concat!("Python mirror of [`", stringify!($core), "`].")]
        #[pyo3::pyclass(eq, eq_int, frozen, hash, from_py_object, name = $name, module = "diffipc")]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[allow(non_camel_case_types)]
        pub enum $py {
            $($variant,)+
            $($auto,)?
        }

        impl From<$py> for $core {
            fn from(value: $py) -> Self {
                match value {
                    $($py::$variant => <$core>::$variant,)+
                    $($py::$auto => <$core>::$auto,)?
                }
            }
        }

        impl From<$core> for $py {
            fn from(value: $core) -> Self {
                match value {
                    $(<$core>::$variant => $py::$variant,)+
                    $(<$core>::$auto => $py::$auto,)?
                }
            }
        }

        #[pyo3::pymethods]
        impl $py {
            /// The member's name, as in IPC Toolkit.
            #[getter]
            fn name(&self) -> &'static str {
                match self {
                    $($py::$variant => stringify!($variant),)+
                    $($py::$auto => stringify!($auto),)?
                }
            }

            /// Every member except AUTO.
            #[classattr]
            #[pyo3(name = "ALL")]
            fn all() -> Vec<$py> {
                vec![$($py::$variant),+]
            }

        }
    };
}

pub(crate) use mirror_enum;
