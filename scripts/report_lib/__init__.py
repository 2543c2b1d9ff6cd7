"""scripts/report: the run report (see docs/report.md)."""
