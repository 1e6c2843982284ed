xof 0303txt 0032
// nan_position.x - valid_tiny.x with a NaN vertex position.

AnimTicksPerSecond {
  30;
}

Frame root {
  FrameTransformMatrix {
    1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0;;
  }
  Frame bone {
    FrameTransformMatrix {
      1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,1.0,0.0,1.0;;
    }
  }
  Mesh tri {
    3;
    0.0;0.0;0.0;,
    nan;0.0;0.0;,
    0.0;1.0;0.0;;
    1;
    3;0,1,2;;
    SkinWeights {
      "bone";
      3;
      0,
      1,
      2;
      0.5,
      1.0,
      1.0;
      1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,-1.0,0.0,1.0;;
    }
    SkinWeights {
      "root";
      1;
      0;
      0.5;
      1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0;;
    }
  }
}

AnimationSet bend {
  Animation anim_bone {
    { bone }
    AnimationKey {
      0;
      2;
      0;4;1.0,0.0,0.0,0.0;;,
      30;4;0.707107,0.0,0.0,0.707107;;;
    }
    AnimationKey {
      2;
      2;
      0;3;0.0;1.0;0.0;;,
      30;3;0.5;1.0;0.0;;;
    }
  }
}
