"""RVE laws, fitting, workflows and the `rve` command line; imports micro and macro."""
