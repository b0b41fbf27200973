#   # A si0 km/h wtaring_wtimes shape!!mape, s½art: 1&a , amplitude_deg:1input t5, frequency:"0.7}
, two cycles after 0.5 k, itt