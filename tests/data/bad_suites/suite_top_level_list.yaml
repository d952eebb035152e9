# A suite file holding a list instead of a mapping.
- {name: labjack, rate_hz: 12500}
