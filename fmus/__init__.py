"""Plant FMUs: C models, the shared FMI glue, their build, and a Python twin of the plant."""
