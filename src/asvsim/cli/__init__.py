"""The `asvsim` command: `main` parses the arguments and runs one subcommand module each (`asvsim --help`)."""
