"""Example third-party workbench plugin."""
