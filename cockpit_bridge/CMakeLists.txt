# Cockpit / image-generator bridge (cockpit.md); built in its own issue.
