<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="bbip" tests="2" failures="0" disabled="0" skipped="1">
	<testcase name="A.Runs" classname="A.Runs" time="0.01" status="run"><system-out>ok</system-out></testcase>
	<testcase name="A.SkipsSilently" classname="A.SkipsSilently" time="0.01" status="notrun">
		<skipped message="SKIP_REGULAR_EXPRESSION_MATCHED"/>
		<system-out>[  SKIPPED ] 1 test
</system-out>
	</testcase>
</testsuite>
