//! The `dwa-studio` command line (SPEC section 8): one file per command.
