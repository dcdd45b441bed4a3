<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="bbip" tests="1" failures="0" disabled="1" skipped="0">
	<testcase name="A.DISABLED_Off" classname="A.DISABLED_Off" time="0" status="disabled"><system-out>Disabled</system-out></testcase>
</testsuite>
