"""Flight logs in: PX4 ULog, ArduPilot DataFlash, MAVLink telemetry, ROS 1 and ROS 2 bags.

:func:`read_log` turns a log file into one named series (:class:`LogSeries`): times in s of the
log's own clock, values in SI units, and the conventions named (ground axes, body axes, the
quaternion order ``wxyz``, scalar first, rotating body components into ground components).  The
format is recognised from the content (:mod:`~unsteady_frames.core.logs.formats`), never from the
file name; gzip and zstd files are decompressed first, within a size limit.

What is read by default (a :class:`Source` names another topic, instance, fields or window):

=========  ================================  ===============================  =====================
format     attitude                          position                         gyro / accelerometer
=========  ================================  ===============================  =====================
ULog       ``vehicle_attitude.q``            ``vehicle_local_position``       ``vehicle_angular_
           (NED, FRD)                        x, y, z (NED, origin ``ref_lat``  velocity.xyz``, else
                                             ...), else ``vehicle_global_     ``sensor_combined.
                                             position``, ``vehicle_gps_       gyro_rad``;
                                             position`` (geodetic)            ``sensor_combined.
                                                                              accelerometer_m_s2``
DataFlash  ``XKQ`` Q1-Q4 (core 0), else      ``XKF1`` PN, PE, PD (core 0),    ``IMU`` GyrX-Z,
           ``ATT`` Roll, Pitch, Yaw (deg)    else ``POS`` Lat, Lng, Alt       AccX-Z (sensor 0)
tlog       ``ATTITUDE_QUATERNION`` q1-q4,    ``LOCAL_POSITION_NED`` x, y, z,  ``HIGHRES_IMU``, else
           else ``ATTITUDE`` (rad)           else ``GLOBAL_POSITION_INT``     ``RAW_IMU``,
                                                                              ``SCALED_IMU``
ROS bags   PoseStamped, Odometry, Imu,       PoseStamped, Odometry,           Imu ``angular_
           TFMessage (ENU, FLU)              TFMessage                        velocity``, ``linear_
                                                                              acceleration``
=========  ================================  ===============================  =====================

Euler angles (``ATT``, ``ATTITUDE``) are the 3-2-1 sequence, converted with scipy's
``Rotation.from_euler("ZYX", [yaw, pitch, roll])``.  Geodetic positions become a local tangent
plane with pyproj (:mod:`~unsteady_frames.core.logs.geodetic`) at ``Source.origin``, else the
first sample.  The time rules (:mod:`~unsteady_frames.core.logs.timeline`): exact duplicate times
dropped and counted, a time going backwards an error, gaps beyond 5 median steps returned.
Every failure is a :class:`LogError`.  ``docs/logs.md`` says the same for users.
"""

from unsteady_frames.core.logs.errors import LogError
from unsteady_frames.core.logs.formats import MAX_LOG_BYTES
from unsteady_frames.core.logs.model import LogSeries, Quantity, Source
from unsteady_frames.core.logs.reading import read_log

__all__ = ["MAX_LOG_BYTES", "LogError", "LogSeries", "Quantity", "Source", "read_log"]
