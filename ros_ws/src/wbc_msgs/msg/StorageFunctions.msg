# Per-level storage functions of the multi-level compliance controller (Sec. 5.2.4, eq. 5.64)
# and the storage function of the base admittance (eq. 5.21). Published by wbc_controller.
std_msgs/Header header      # stamp: controller time of the state the values belong to
string hierarchy            # name of the hierarchy that produced the values
LevelStorage[] levels       # ordered by priority, highest first
LevelStorage mobile_base    # mobile impedance storage S_m (5.21)
float64 total               # sum of all storages [J]
