image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [ 496.29263,   0.     , 329.05537,
            0.     , 496.09669, 238.01562,
            0.     ,   0.     ,   1.     ]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.087962, -0.174155, 0.000462, 0.000706, 0.000000]
rectification_matrix:
  rows: 3
  cols: 3
  data: [ 1.,  0.,  0.,
          0.,  1.,  0.,
          0.,  0.,  1.]
projection_matrix:
  rows: 3
  cols: 4
  data: [ 503.46216,   0.     , 329.80179,   0.     ,
            0.     , 504.54126, 238.19427,   0.     ,
            0.     ,   0.     ,   1.     ,   0.     ]
