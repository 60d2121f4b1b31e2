"""Sub-commands of `rve`; each module defines add_arguments(parser) and run(args)."""
