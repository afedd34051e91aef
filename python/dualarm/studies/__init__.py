"""Studies: scenarios and study files by parameter name, their runs on the engine, stored and answered in a report and figures."""
