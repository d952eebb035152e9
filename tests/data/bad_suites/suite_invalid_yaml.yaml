# A suite with a tab in its indentation.
name: tabbed
boards:
	- {name: labjack, rate_hz: 12500}
