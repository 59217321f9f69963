"""Settings of the RAPID post-processor (ExportOptions.settings)."""

SETTINGS = {
    "ptp_full_speed": 5000.0,  # mm/s a MoveJ gets for PTP 100 % (MoveJ speeds are TCP speeds)
    "ptp_zone_full": 100.0,  # mm standing in for a PTP zone of 100 % (RAPID zones are distances)
    "spline_zone": 1.0,  # mm between the MoveC/MoveL segments of a spline
    "conf": True,  # ConfJ \On; ConfL \On: the robot keeps the written configurations
    "signal_names": "name",  # "name": the cell's signal names; "number": do<n> / di<n>
    "entry": "main",  # the procedure the controller starts
}
