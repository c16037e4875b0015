# Emission model of each SUMO vehicle type (vType id -> NeuralMOVES class
# source_type:fuel:model_year) and the weather of the runs.
#
# Source types: motorcycle, passenger_car, passenger_truck, light_commercial_truck, transit_bus.
# Fuels: gasoline, diesel (no diesel motorcycle). Model years 2009-2019.

# Ambient conditions shared by every vehicle of a run.
ambient:
  temperature_c: 20          # [-40, 50] deg C
  relative_humidity_pct: 50  # [0, 100] %

# Used for vehicle types not listed below; remove it to make an unlisted type an error.
default: passenger_car:gasoline:2015

vehicle_types:
  human: passenger_car:gasoline:2015
  av: passenger_car:gasoline:2015

# Folder holding neuralmoves.json; relative paths are taken from this file's folder. When absent,
# $ECO_NEURALMOVES_DIR or the folder compiled into the build is used.
# model_dir: ../../../shared/data/neuralmoves
